//! H.264 video in an MP4 file: OpenH264 (compiled from source by the `openh264` crate) encodes
//! each RGB frame; a small ISO base-media muxer (ISO/IEC 14496-12 and -15) writes one video
//! track with the index (`moov`) before the samples (`mdat`), so a browser starts playing before
//! the whole file has arrived.
//!
//! The muxer is ours because it is small (one track, one chunk, constant frame rate) and so that
//! the file's structure is ours to test; `ffprobe` (Debian's ffmpeg, an independent decoder)
//! checks every file the tests write.

use openh264::OpenH264API;
use openh264::encoder::{
    BitRate, Encoder, EncoderConfig, FrameRate, FrameType, IntraFramePeriod, QpRange,
    RateControlMode,
};
use openh264::formats::{RgbSliceU8, YUVBuffer};

/// One encoded frame: its NAL units, each prefixed by its 4-byte length (the `avcC` form).
struct Sample {
    data: Vec<u8>,
    sync: bool,
}

/// Encodes RGB frames into an MP4 held in memory until [`Mp4::finish`].
pub struct Mp4 {
    encoder: Encoder,
    width: usize,
    height: usize,
    fps: u32,
    sps: Option<Vec<u8>>,
    pps: Option<Vec<u8>>,
    samples: Vec<Sample>,
    yuv: YUVBuffer,
}

/// The NAL units of an Annex-B stream without their start codes.
fn nal_payloads(stream: &[u8]) -> Vec<&[u8]> {
    let mut starts = Vec::new();
    let mut i = 0;
    while i + 3 <= stream.len() {
        if stream[i] == 0 && stream[i + 1] == 0 && stream[i + 2] == 1 {
            starts.push(i + 3);
            i += 3;
        } else {
            i += 1;
        }
    }
    starts
        .iter()
        .enumerate()
        .map(|(k, &s)| {
            let mut end = starts.get(k + 1).map_or(stream.len(), |&n| n - 3);
            // A 4-byte start code's leading zero belongs to it, not to the previous unit.
            while k + 1 < starts.len() && end > s && stream[end - 1] == 0 {
                end -= 1;
            }
            &stream[s..end]
        })
        .collect()
}

impl Mp4 {
    /// An encoder for `width` x `height` frames (even numbers: the chroma planes are half size)
    /// at `fps` frames per second, at about `bitrate` bits per second.
    pub fn new(width: u32, height: u32, fps: u32, bitrate: u32) -> Result<Mp4, String> {
        if !width.is_multiple_of(2) || !height.is_multiple_of(2) || width < 16 || height < 16 {
            return Err(format!(
                "frame size {width}x{height}: both must be even and at least 16"
            ));
        }
        if !(1..=120).contains(&fps) {
            return Err(format!("--fps {fps}: allowed 1 to 120"));
        }
        let config = EncoderConfig::new()
            .bitrate(BitRate::from_bps(bitrate))
            .max_frame_rate(FrameRate::from_hz(fps as f32))
            .rate_control_mode(RateControlMode::Off)
            .qp(QpRange::new(24, 30))
            .skip_frames(false)
            // A key frame every two seconds: seeking in a player stays quick.
            .intra_frame_period(IntraFramePeriod::from_num_frames(2 * fps))
            .num_threads(1);
        let encoder = Encoder::with_api_config(OpenH264API::from_source(), config)
            .map_err(|e| format!("starting the H.264 encoder: {e}"))?;
        Ok(Mp4 {
            encoder,
            width: width as usize,
            height: height as usize,
            fps,
            sps: None,
            pps: None,
            samples: Vec::new(),
            yuv: YUVBuffer::new(width as usize, height as usize),
        })
    }

    /// Encodes one RGB frame (width x height x 3 bytes, top row first).
    pub fn push(&mut self, rgb: &[u8]) -> Result<(), String> {
        self.yuv
            .read_rgb(RgbSliceU8::new(rgb, (self.width, self.height)));
        let stream = self
            .encoder
            .encode(&self.yuv)
            .map_err(|e| format!("encoding frame {}: {e}", self.samples.len()))?;
        let sync = matches!(stream.frame_type(), FrameType::IDR);
        let bytes = stream.to_vec();
        let mut data = Vec::new();
        for nal in nal_payloads(&bytes) {
            match nal.first().map(|b| b & 0x1f) {
                Some(7) => self.sps = self.sps.take().or_else(|| Some(nal.to_vec())),
                Some(8) => self.pps = self.pps.take().or_else(|| Some(nal.to_vec())),
                Some(_) => {
                    data.extend_from_slice(&(nal.len() as u32).to_be_bytes());
                    data.extend_from_slice(nal);
                }
                None => {}
            }
        }
        if data.is_empty() {
            return Err(format!(
                "encoding frame {}: the encoder returned no picture",
                self.samples.len()
            ));
        }
        self.samples.push(Sample { data, sync });
        Ok(())
    }

    /// Frames encoded so far.
    pub fn frames(&self) -> usize {
        self.samples.len()
    }

    /// The whole MP4 file.
    pub fn finish(self) -> Result<Vec<u8>, String> {
        let (Some(sps), Some(pps)) = (&self.sps, &self.pps) else {
            return Err("no frames encoded (no sequence parameter set)".into());
        };
        if sps.len() < 4 {
            return Err("the encoder's sequence parameter set is too short".into());
        }
        let ftyp = boxed(
            b"ftyp",
            &cat(&[b"isom", &512u32.to_be_bytes(), b"isomiso2avc1mp41"]),
        );
        // The chunk offset depends on the index's size, which does not depend on the offset.
        let moov_len = self.moov(sps, pps, 0).len();
        let offset = ftyp.len() + moov_len + 8;
        let moov = self.moov(sps, pps, offset as u32);
        let payload: usize = self.samples.iter().map(|s| s.data.len()).sum();
        let mut out = Vec::with_capacity(offset + payload);
        out.extend_from_slice(&ftyp);
        out.extend_from_slice(&moov);
        out.extend_from_slice(&((payload + 8) as u32).to_be_bytes());
        out.extend_from_slice(b"mdat");
        for s in &self.samples {
            out.extend_from_slice(&s.data);
        }
        Ok(out)
    }

    fn moov(&self, sps: &[u8], pps: &[u8], chunk_offset: u32) -> Vec<u8> {
        let n = self.samples.len() as u32;
        let (w, h) = (self.width as u32, self.height as u32);
        let matrix = cat(&[
            &0x0001_0000u32.to_be_bytes(),
            &[0; 12],
            &0x0001_0000u32.to_be_bytes(),
            &[0; 12],
            &0x4000_0000u32.to_be_bytes(),
        ]);
        let mvhd = full(
            b"mvhd",
            0,
            &cat(&[
                &[0; 8],
                &self.fps.to_be_bytes(),
                &n.to_be_bytes(),
                &0x0001_0000u32.to_be_bytes(),
                &0x0100u16.to_be_bytes(),
                &[0; 10],
                &matrix,
                &[0; 24],
                &2u32.to_be_bytes(),
            ]),
        );
        let tkhd = full(
            b"tkhd",
            3,
            &cat(&[
                &[0; 8],
                &1u32.to_be_bytes(),
                &[0; 4],
                &n.to_be_bytes(),
                &[0; 8],
                &[0; 8],
                &matrix,
                &(w << 16).to_be_bytes(),
                &(h << 16).to_be_bytes(),
            ]),
        );
        let mdhd = full(
            b"mdhd",
            0,
            &cat(&[
                &[0; 8],
                &self.fps.to_be_bytes(),
                &n.to_be_bytes(),
                &0x55c4u16.to_be_bytes(),
                &[0; 2],
            ]),
        );
        let hdlr = full(
            b"hdlr",
            0,
            &cat(&[&[0; 4], b"vide", &[0; 12], b"linkbots video\0"]),
        );
        let vmhd = full(b"vmhd", 1, &[0; 8]);
        let dinf = boxed(
            b"dinf",
            &full(
                b"dref",
                0,
                &cat(&[&1u32.to_be_bytes(), &full(b"url ", 1, &[])]),
            ),
        );
        let avcc = boxed(
            b"avcC",
            &cat(&[
                &[1, sps[1], sps[2], sps[3], 0xff, 0xe1],
                &(sps.len() as u16).to_be_bytes(),
                sps,
                &[1],
                &(pps.len() as u16).to_be_bytes(),
                pps,
            ]),
        );
        let mut name = [0u8; 32];
        name[0] = 8;
        name[1..9].copy_from_slice(b"linkbots");
        let avc1 = boxed(
            b"avc1",
            &cat(&[
                &[0; 6],
                &1u16.to_be_bytes(),
                &[0; 16],
                &(w as u16).to_be_bytes(),
                &(h as u16).to_be_bytes(),
                &0x0048_0000u32.to_be_bytes(),
                &0x0048_0000u32.to_be_bytes(),
                &[0; 4],
                &1u16.to_be_bytes(),
                &name,
                &0x0018u16.to_be_bytes(),
                &0xffffu16.to_be_bytes(),
                &avcc,
            ]),
        );
        let stsd = full(b"stsd", 0, &cat(&[&1u32.to_be_bytes(), &avc1]));
        let stts = full(
            b"stts",
            0,
            &cat(&[&1u32.to_be_bytes(), &n.to_be_bytes(), &1u32.to_be_bytes()]),
        );
        let sync: Vec<u32> = (1..=n)
            .filter(|&k| self.samples[k as usize - 1].sync)
            .collect();
        let mut stss_body = (sync.len() as u32).to_be_bytes().to_vec();
        for k in sync {
            stss_body.extend_from_slice(&k.to_be_bytes());
        }
        let stss = full(b"stss", 0, &stss_body);
        let stsc = full(
            b"stsc",
            0,
            &cat(&[
                &1u32.to_be_bytes(),
                &1u32.to_be_bytes(),
                &n.to_be_bytes(),
                &1u32.to_be_bytes(),
            ]),
        );
        let mut stsz_body = cat(&[&0u32.to_be_bytes(), &n.to_be_bytes()]);
        for s in &self.samples {
            stsz_body.extend_from_slice(&(s.data.len() as u32).to_be_bytes());
        }
        let stsz = full(b"stsz", 0, &stsz_body);
        let stco = full(
            b"stco",
            0,
            &cat(&[&1u32.to_be_bytes(), &chunk_offset.to_be_bytes()]),
        );
        let stbl = boxed(b"stbl", &cat(&[&stsd, &stts, &stss, &stsc, &stsz, &stco]));
        let minf = boxed(b"minf", &cat(&[&vmhd, &dinf, &stbl]));
        let mdia = boxed(b"mdia", &cat(&[&mdhd, &hdlr, &minf]));
        let trak = boxed(b"trak", &cat(&[&tkhd, &mdia]));
        boxed(b"moov", &cat(&[&mvhd, &trak]))
    }
}

fn cat(parts: &[&[u8]]) -> Vec<u8> {
    parts.concat()
}

/// A box: 32-bit size, four-character type, body.
fn boxed(kind: &[u8; 4], body: &[u8]) -> Vec<u8> {
    cat(&[&((body.len() + 8) as u32).to_be_bytes(), kind, body])
}

/// A full box: a box whose body starts with a version byte (0 here) and 24 bits of flags.
fn full(kind: &[u8; 4], flags: u32, body: &[u8]) -> Vec<u8> {
    boxed(kind, &cat(&[&(flags & 0x00ff_ffff).to_be_bytes(), body]))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The top-level boxes of a file, as (type, size).
    fn top_boxes(file: &[u8]) -> Vec<(String, usize)> {
        let mut out = Vec::new();
        let mut i = 0;
        while i + 8 <= file.len() {
            let size = u32::from_be_bytes([file[i], file[i + 1], file[i + 2], file[i + 3]]);
            out.push((
                String::from_utf8_lossy(&file[i + 4..i + 8]).into_owned(),
                size as usize,
            ));
            i += size as usize;
        }
        assert_eq!(i, file.len(), "boxes tile the file");
        out
    }

    #[test]
    fn start_codes_are_split_off() {
        let s = [
            0, 0, 0, 1, 0x67, 1, 2, 0, 0, 1, 0x68, 3, 0, 0, 0, 1, 0x65, 4, 0,
        ];
        let nals = nal_payloads(&s);
        assert_eq!(
            nals,
            vec![&[0x67, 1, 2][..], &[0x68, 3][..], &[0x65, 4, 0][..]]
        );
    }

    #[test]
    fn a_short_movie_has_its_index_first_and_every_frame() {
        let (w, h) = (64, 48);
        let mut m = Mp4::new(w, h, 10, 200_000).expect("encoder");
        for k in 0..25u8 {
            let frame: Vec<u8> = (0..w * h * 3)
                .map(|i| (i as u8).wrapping_add(k * 9))
                .collect();
            m.push(&frame).expect("frame");
        }
        assert_eq!(m.frames(), 25);
        let file = m.finish().expect("file");
        let boxes = top_boxes(&file);
        let kinds: Vec<&str> = boxes.iter().map(|(k, _)| k.as_str()).collect();
        assert_eq!(kinds, ["ftyp", "moov", "mdat"]);
        let first_key = file.windows(4).position(|w| w == b"stss").expect("stss");
        // One sync sample every 2 s at 10 fps: frames 1, 21.
        let count = u32::from_be_bytes(file[first_key + 8..first_key + 12].try_into().expect("4"));
        assert_eq!(count, 2);
    }

    #[test]
    fn odd_sizes_and_rates_are_refused() {
        assert!(Mp4::new(65, 48, 10, 1).err().expect("odd").contains("even"));
        assert!(
            Mp4::new(64, 48, 0, 1)
                .err()
                .expect("fps")
                .contains("1 to 120")
        );
    }
}
