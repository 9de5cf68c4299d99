//! linkbots-fingerprint: the one content hash of linkbots.
//!
//! FNV-1a, 64 bit. Std's hasher is not stable across Rust versions and platforms, while the
//! fingerprints made here are stored (pipeline lock files, sweep locks and HDF5 attributes,
//! the CI baseline, code versions) and compared later, so they must never change; "same input
//! or not" needs no cryptographic strength (this detects changes, not tampering). It has no
//! dependencies and is `const`, so a build script and a compile-time constant can use it too.
//!
//! Every fingerprint is the plain FNV-1a of a byte stream; callers differ only in what they
//! feed. [`Hasher`] feeds pieces one after another (no separators are added), and
//! [`hash_parts`] ends every part with a terminator byte, as the baseline's fingerprints do.

/// FNV-1a 64-bit offset basis: the hash of no bytes.
const OFFSET_BASIS: u64 = 0xcbf2_9ce4_8422_2325;

/// FNV-1a 64-bit prime.
const PRIME: u64 = 0x0000_0100_0000_01b3;

/// Folds `bytes` into the running hash `h` (the single FNV-1a loop every function here uses).
const fn fold(mut h: u64, bytes: &[u8]) -> u64 {
    let mut i = 0;
    while i < bytes.len() {
        h ^= bytes[i] as u64;
        h = h.wrapping_mul(PRIME);
        i += 1;
    }
    h
}

/// FNV-1a of a byte string. `const`, so a source file included with `include_bytes!` can be
/// hashed at compile time.
pub const fn fnv1a(bytes: &[u8]) -> u64 {
    fold(OFFSET_BASIS, bytes)
}

/// A hash as 16 lower-case hex digits (the form every stored fingerprint takes), for const
/// contexts where `format!` is not available.
pub const fn hex_digits(h: u64) -> [u8; 16] {
    const DIGITS: &[u8; 16] = b"0123456789abcdef";
    let mut out = [0u8; 16];
    let mut i = 0;
    while i < 16 {
        out[i] = DIGITS[((h >> (60 - 4 * i)) & 0xf) as usize];
        i += 1;
    }
    out
}

/// A hash as 16 lower-case hex digits, zero-padded (the form every stored fingerprint takes).
pub fn hex(h: u64) -> String {
    format!("{h:016x}")
}

/// FNV-1a of `parts`, each followed by the byte `terminator`, so that `["ab", "c"]` and
/// `["a", "bc"]` differ. The baseline's spec and scene fingerprints use `0xff`, a byte that
/// valid UTF-8 text never contains.
pub fn hash_parts(parts: &[&[u8]], terminator: u8) -> u64 {
    let mut h = Hasher::new();
    for p in parts {
        h.write(p);
        h.write(&[terminator]);
    }
    h.finish()
}

/// Streaming FNV-1a: pieces written one after another hash exactly as their concatenation
/// (nothing is inserted between them), for inputs built up incrementally such as directory
/// trees or many files.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Hasher(u64);

impl Hasher {
    /// A hasher that has seen no bytes yet.
    pub const fn new() -> Self {
        Hasher(OFFSET_BASIS)
    }

    /// Feeds `bytes`.
    pub fn write(&mut self, bytes: &[u8]) {
        self.0 = fold(self.0, bytes);
    }

    /// The hash of everything fed so far.
    pub const fn finish(&self) -> u64 {
        self.0
    }

    /// [`Hasher::finish`] as 16 hex digits.
    pub fn hex(&self) -> String {
        hex(self.0)
    }
}

impl Default for Hasher {
    fn default() -> Self {
        Hasher::new()
    }
}

#[cfg(test)]
mod tests;
