//! A minimal writer of the GSD 2.1 file layer (glotzerlab/gsd `doc/file-layer.rst`, `gsd/gsd.c`):
//! a whole file built in memory from frames of named chunks, then written in one go.
//!
//! Why our own and not the `hoomd-gsd` crate: that crate needs Rust 1.95 (the workspace supports
//! 1.89) and brings memory maps and four more crates, while writing the layer is one page: a
//! 256-byte header, a NUL-separated name list, a sorted index of 32-byte entries and the raw
//! chunks, all little-endian. The schema (which chunks, what they mean) is the caller's.

/// The GSD magic number, first 8 bytes of every file.
const MAGIC: u64 = 0x65DF_65DF_65DF_65DF;
/// File layer 2.1 (`major << 16 | minor`), the version the C library writes today.
const GSD_VERSION: u32 = 2 << 16 | 1;
/// Name-list blocks are sized in units of 64 bytes (`GSD_NAME_SIZE`).
const NAME_BLOCK: usize = 64;
/// Bytes of the header block.
const HEADER: usize = 256;
/// Bytes of one index entry.
const ENTRY: usize = 32;

/// A chunk's element type and data; the numbers are `enum gsd_type`.
#[derive(Debug, Clone, PartialEq)]
pub enum Values {
    /// `GSD_TYPE_UINT8` (1).
    U8(Vec<u8>),
    /// `GSD_TYPE_UINT32` (3).
    U32(Vec<u32>),
    /// `GSD_TYPE_UINT64` (4).
    U64(Vec<u64>),
    /// `GSD_TYPE_INT8` (5): HOOMD stores type names as int8 rows.
    I8(Vec<u8>),
    /// `GSD_TYPE_FLOAT` (9).
    F32(Vec<f32>),
    /// `GSD_TYPE_DOUBLE` (10).
    F64(Vec<f64>),
}

impl Values {
    fn type_id(&self) -> u8 {
        match self {
            Values::U8(_) => 1,
            Values::U32(_) => 3,
            Values::U64(_) => 4,
            Values::I8(_) => 5,
            Values::F32(_) => 9,
            Values::F64(_) => 10,
        }
    }

    fn len(&self) -> usize {
        match self {
            Values::U8(v) | Values::I8(v) => v.len(),
            Values::U32(v) => v.len(),
            Values::U64(v) => v.len(),
            Values::F32(v) => v.len(),
            Values::F64(v) => v.len(),
        }
    }

    fn bytes(&self, out: &mut Vec<u8>) {
        match self {
            Values::U8(v) | Values::I8(v) => out.extend_from_slice(v),
            Values::U32(v) => v.iter().for_each(|x| out.extend(x.to_le_bytes())),
            Values::U64(v) => v.iter().for_each(|x| out.extend(x.to_le_bytes())),
            Values::F32(v) => v.iter().for_each(|x| out.extend(x.to_le_bytes())),
            Values::F64(v) => v.iter().for_each(|x| out.extend(x.to_le_bytes())),
        }
    }
}

/// One data chunk: `n` rows of `m` columns (C order, `m` fastest).
#[derive(Debug, Clone, PartialEq)]
pub struct Chunk {
    /// Chunk name, e.g. `particles/position`.
    pub name: &'static str,
    /// Rows.
    pub n: u64,
    /// Columns.
    pub m: u32,
    /// `n * m` values.
    pub values: Values,
}

/// Builds a GSD file: frames of chunks, then [`finish`](Self::finish) gives the bytes.
#[derive(Debug)]
pub struct Builder {
    application: String,
    schema: &'static str,
    schema_version: u32,
    names: Vec<&'static str>,
    /// Each frame's chunks with their name's id (index in `names`).
    frames: Vec<Vec<(u16, Chunk)>>,
}

impl Builder {
    /// A file of `schema` at `(major, minor)` written by `application` (both cut to 63 bytes, as
    /// the header's 64-byte fields hold a NUL-terminated string).
    pub fn new(application: &str, schema: &'static str, version: (u16, u16)) -> Self {
        Builder {
            application: application.to_string(),
            schema,
            schema_version: u32::from(version.0) << 16 | u32::from(version.1),
            names: Vec::new(),
            frames: Vec::new(),
        }
    }

    /// Adds a frame. A frame without chunks would not count as a frame for GSD readers (they
    /// count frames from the index), so every frame must have one; the caller's schema writes
    /// `configuration/step` in every frame.
    pub fn frame(&mut self, chunks: Vec<Chunk>) {
        let mut with_ids: Vec<(u16, Chunk)> = chunks
            .into_iter()
            .map(|c| {
                debug_assert_eq!(c.values.len() as u64, c.n * u64::from(c.m), "{}", c.name);
                let id = match self.names.iter().position(|n| *n == c.name) {
                    Some(i) => i,
                    None => {
                        self.names.push(c.name);
                        self.names.len() - 1
                    }
                };
                (id as u16, c)
            })
            .collect();
        with_ids.sort_by_key(|&(id, _)| id);
        self.frames.push(with_ids);
    }

    /// The whole file: header, name list, index (sorted by frame, then name id, as the 2.x
    /// reader's binary search needs), then the data chunks.
    pub fn finish(self) -> Vec<u8> {
        let mut names = Vec::new();
        for n in &self.names {
            names.extend_from_slice(n.as_bytes());
            names.push(0);
        }
        // At least one NUL after the last name marks the end of the list, and the block's last
        // byte must be NUL.
        let name_blocks = (names.len() + 1).div_ceil(NAME_BLOCK);
        names.resize(name_blocks * NAME_BLOCK, 0);

        let entries: usize = self.frames.iter().map(Vec::len).sum();
        // One spare all-zero entry ends the list for readers that scan for location 0.
        let allocated = entries + 1;
        let namelist_location = HEADER;
        let index_location = namelist_location + names.len();
        let data_location = index_location + allocated * ENTRY;

        let mut index = Vec::with_capacity(allocated * ENTRY);
        let mut data = Vec::new();
        for (frame, chunks) in self.frames.iter().enumerate() {
            for (id, c) in chunks {
                index.extend((frame as u64).to_le_bytes());
                index.extend(c.n.to_le_bytes());
                index.extend(((data_location + data.len()) as i64).to_le_bytes());
                index.extend(c.m.to_le_bytes());
                index.extend(id.to_le_bytes());
                index.push(c.values.type_id());
                index.push(0);
                c.values.bytes(&mut data);
            }
        }
        index.resize(allocated * ENTRY, 0);

        let mut out = Vec::with_capacity(data_location + data.len());
        out.extend(MAGIC.to_le_bytes());
        out.extend((index_location as u64).to_le_bytes());
        out.extend((allocated as u64).to_le_bytes());
        out.extend((namelist_location as u64).to_le_bytes());
        out.extend((name_blocks as u64).to_le_bytes());
        out.extend(self.schema_version.to_le_bytes());
        out.extend(GSD_VERSION.to_le_bytes());
        out.extend(fixed_name(&self.application));
        out.extend(fixed_name(self.schema));
        out.resize(HEADER, 0);
        out.extend(names);
        out.extend(index);
        out.extend(data);
        out
    }
}

/// A header name field: at most 63 bytes (cut at a character boundary) and NUL padding.
fn fixed_name(s: &str) -> [u8; NAME_BLOCK] {
    let mut end = s.len().min(NAME_BLOCK - 1);
    while !s.is_char_boundary(end) {
        end -= 1;
    }
    let mut b = [0; NAME_BLOCK];
    b[..end].copy_from_slice(&s.as_bytes()[..end]);
    b
}

#[cfg(test)]
mod tests {
    use super::*;

    fn u64_at(b: &[u8], at: usize) -> u64 {
        u64::from_le_bytes(b[at..at + 8].try_into().expect("8 bytes"))
    }

    /// The layout the C reader checks on open: magic and version, the name list inside the file
    /// and NUL-terminated, entries sorted by (frame, id) pointing at their data.
    #[test]
    fn header_names_and_sorted_index() {
        let mut b = Builder::new("linkbots test", "hoomd", (1, 4));
        let step = |s| Chunk {
            name: "configuration/step",
            n: 1,
            m: 1,
            values: Values::U64(vec![s]),
        };
        let pos = Chunk {
            name: "particles/position",
            n: 1,
            m: 3,
            values: Values::F32(vec![1.0, 2.0, 0.0]),
        };
        // Out of id order on purpose: the writer sorts.
        b.frame(vec![step(0), pos.clone()]);
        b.frame(vec![pos, step(10)]);
        let f = b.finish();
        assert_eq!(u64_at(&f, 0), MAGIC);
        assert_eq!(
            u32::from_le_bytes(f[44..48].try_into().expect("4")),
            GSD_VERSION
        );
        assert_eq!(
            u32::from_le_bytes(f[40..44].try_into().expect("4")),
            1 << 16 | 4
        );
        assert_eq!(&f[48..61], b"linkbots test");
        assert_eq!(&f[112..117], b"hoomd");
        let (index, allocated) = (u64_at(&f, 8) as usize, u64_at(&f, 16) as usize);
        let (names, blocks) = (u64_at(&f, 24) as usize, u64_at(&f, 32) as usize);
        assert_eq!((allocated, blocks), (5, 1));
        assert_eq!(
            &f[names..names + 38],
            b"configuration/step\0particles/position\0"
        );
        assert_eq!(f[names + blocks * NAME_BLOCK - 1], 0);
        let entry = |k: usize| {
            let e = index + k * ENTRY;
            (u64_at(&f, e), u16::from_le_bytes([f[e + 28], f[e + 29]]))
        };
        assert_eq!(
            (0..4).map(entry).collect::<Vec<_>>(),
            [(0, 0), (0, 1), (1, 0), (1, 1)]
        );
        // The last step chunk (frame 1, id 0) holds 10.
        let loc = u64_at(&f, index + 2 * ENTRY + 16) as usize;
        assert_eq!(u64_at(&f, loc), 10);
        assert_eq!(u64_at(&f, index + 4 * ENTRY + 16), 0, "spare entry is zero");
    }
}
