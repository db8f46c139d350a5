//! Expected, actual and difference images of one read-back, for a person to look at.
//!
//! 8-bit colour (RGBA8, R8, RGBA8_SNORM) and stencil are written as PNG (stencil scaled to the
//! largest index present); float colour and depth as OpenEXR (depth and one-channel colour as a
//! one-channel "Y" image, D16/D24 normalized to [0, 1]). "Expected" shows one allowed value per
//! texel: the spec's value where it determines one, else a value inside the allowed set (a
//! magenta/black checker, NaN in one-channel EXR, only where anything is allowed); "open"
//! (PNG) marks with the checker the texels the spec leaves open. Colour PNGs are opaque, their
//! alpha written beside them as a grey "-alpha" image. "Difference" (always PNG) shows texels
//! outside the allowed set in red and those inside as dimmed grey. Rows are flipped to
//! top-down. Files are written to a temporary name and renamed.

use std::io;
use std::path::{Path, PathBuf};

use umbra_cases::ir::{ChannelType, Readback};
use umbra_oracle::prediction::ExpectedReadback;
use umbra_oracle::store::{Aspect, Plane, Texel};
use umbra_oracle::verdict::texel_values;

/// How a read-back's values become pixels.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Kind {
    /// PNG; raw values divided by `scale` give [0, 1] (`offset` added first, for SNORM).
    Png { scale: f64, offset: f64 },
    /// EXR; raw values divided by `scale` (1 for float colour, 2^bits - 1 for UNORM depth).
    Exr { scale: f64 },
}

/// Writes `<stem>-expected`, `<stem>-actual` (when `actual` is given) and `<stem>-difference`
/// under `dir`; returns the paths written.
pub fn write_images(
    dir: &Path,
    stem: &str,
    expected: &ExpectedReadback,
    actual: Option<&Readback>,
) -> io::Result<Vec<PathBuf>> {
    let plane = &expected.plane;
    let channels = plane.channels();
    let (w, h) = (plane.width, plane.height);
    let actual_values = match actual {
        Some(a) => {
            let v = texel_values(&a.image.texels);
            if a.image.width != w
                || a.image.height != h
                || a.image.channels as usize != channels
                || v.len() != (w * h) as usize * channels
            {
                return Err(io::Error::new(
                    io::ErrorKind::InvalidInput,
                    format!(
                        "{stem}: actual read-back is {}x{}x{} ({} values), expected {w}x{h}x{channels}",
                        a.image.width,
                        a.image.height,
                        a.image.channels,
                        v.len()
                    ),
                ));
            }
            Some(v)
        }
        None => None,
    };
    let kind = kind_of(plane, actual_values.as_deref());
    std::fs::create_dir_all(dir)?;
    let mut written = Vec::new();
    // Expected shows one allowed value per texel (the exact one, or a value inside the first
    // alternative where the spec leaves the texel open); "open" marks the open texels.
    let expected_values: Vec<Option<Vec<f64>>> = (0..h)
        .flat_map(|y| (0..w).map(move |x| (x, y)))
        .map(|(x, y)| chosen_value(plane.texel(x, y), channels))
        .collect();
    let exact: Vec<bool> = plane.texels.iter().map(|t| t.is_exact()).collect();
    written.extend(write_color_and_alpha(
        dir,
        &format!("{stem}-expected"),
        kind,
        plane,
        |i| expected_values[i].clone(),
    )?);
    let mut open = vec![0u8; (w * h * 4) as usize];
    for y in 0..h {
        for x in 0..w {
            let o = row_major(w, h, x, y);
            let px = if exact[(y * w + x) as usize] {
                [0, 0, 0, 255]
            } else {
                checker(x, y)
            };
            open[o * 4..o * 4 + 4].copy_from_slice(&px);
        }
    }
    written.push(write_png(dir, &format!("{stem}-open"), w, h, open)?);
    if let Some(values) = &actual_values {
        written.extend(write_color_and_alpha(
            dir,
            &format!("{stem}-actual"),
            kind,
            plane,
            |i| Some(values[i * channels..(i + 1) * channels].to_vec()),
        )?);
    }
    // Difference: red outside the allowed set, dimmed grey inside (the actual value, or the
    // expected one when there is no actual).
    let mut rgba = vec![0u8; (w * h * 4) as usize];
    for y in 0..h {
        for x in 0..w {
            let i = (y * w + x) as usize;
            let got = match &actual_values {
                Some(v) => Some(v[i * channels..(i + 1) * channels].to_vec()),
                None => expected_values[i].clone().filter(|_| exact[i]),
            };
            let out = row_major(w, h, x, y);
            let px = match got {
                Some(g) if !plane.texel(x, y).admits(&g, channels) => [255, 0, 0, 255],
                Some(g) => {
                    let l = 40 + (luminance(&to_unit(kind, &g)) * 100.0) as u8;
                    [l, l, l, 255]
                }
                None => checker(x, y),
            };
            rgba[out * 4..out * 4 + 4].copy_from_slice(&px);
        }
    }
    written.push(write_png(dir, &format!("{stem}-difference"), w, h, rgba)?);
    Ok(written)
}

/// One value the texel allows: the exact value, or per channel the middle of the first
/// alternative's range (its finite end when the other is unbounded); `None` when a channel is
/// unbounded both ways (anything is allowed).
fn chosen_value(t: &Texel, channels: usize) -> Option<Vec<f64>> {
    t.alternatives[0].value[..channels]
        .iter()
        .map(|r| match (r.lo.is_finite(), r.hi.is_finite()) {
            (true, true) => Some(r.lo + (r.hi - r.lo) / 2.0),
            (true, false) => Some(r.lo),
            (false, true) => Some(r.hi),
            (false, false) => None,
        })
        .collect()
}

/// A plane's image, opaque, and for a PNG with an alpha channel its alpha as a second grey
/// image (`<name>-alpha`), so that a washed-out colour is never alpha in disguise.
fn write_color_and_alpha(
    dir: &Path,
    name: &str,
    kind: Kind,
    plane: &Plane,
    value: impl Fn(usize) -> Option<Vec<f64>>,
) -> io::Result<Vec<PathBuf>> {
    let mut written = vec![write_one(dir, name, kind, plane, &value)?];
    if matches!(kind, Kind::Png { .. }) && plane.aspect == Aspect::Color && plane.channels() == 4 {
        let (w, h) = (plane.width, plane.height);
        let mut rgba = vec![0u8; (w * h * 4) as usize];
        for y in 0..h {
            for x in 0..w {
                let px = match value((y * w + x) as usize) {
                    Some(v) => {
                        let a = (to_unit(kind, &v)[3] * 255.0).round() as u8;
                        [a, a, a, 255]
                    }
                    None => checker(x, y),
                };
                let o = row_major(w, h, x, y);
                rgba[o * 4..o * 4 + 4].copy_from_slice(&px);
            }
        }
        written.push(write_png(dir, &format!("{name}-alpha"), w, h, rgba)?);
    }
    Ok(written)
}

fn kind_of(plane: &Plane, actual: Option<&[f64]>) -> Kind {
    match plane.aspect {
        Aspect::Stencil => {
            let max = plane
                .texels
                .iter()
                .map(|t| t.hull()[0].hi)
                .filter(|v| v.is_finite())
                .chain(actual.unwrap_or(&[]).iter().copied())
                .fold(1.0f64, f64::max);
            Kind::Png {
                scale: max.min(255.0),
                offset: 0.0,
            }
        }
        Aspect::Depth => match plane.format.depth_type() {
            Some(ChannelType::Unorm(b)) => Kind::Exr {
                scale: ((1u64 << b) - 1) as f64,
            },
            _ => Kind::Exr { scale: 1.0 },
        },
        Aspect::Color => match plane.format.color_type() {
            Some(ChannelType::Unorm(b)) if b <= 8 => Kind::Png {
                scale: ((1u64 << b) - 1) as f64,
                offset: 0.0,
            },
            Some(ChannelType::Snorm(b)) if b <= 8 => {
                let m = ((1u64 << (b - 1)) - 1) as f64;
                Kind::Png {
                    scale: 2.0 * m,
                    offset: m,
                }
            }
            Some(ChannelType::Unorm(b)) => Kind::Exr {
                scale: ((1u64 << b) - 1) as f64,
            },
            _ => Kind::Exr { scale: 1.0 },
        },
    }
}

/// The texel's channels as displayable reals (PNG: [0, 1]).
fn to_unit(kind: Kind, v: &[f64]) -> Vec<f64> {
    match kind {
        Kind::Png { scale, offset } => v
            .iter()
            .map(|c| ((c + offset) / scale).clamp(0.0, 1.0))
            .collect(),
        Kind::Exr { scale } => v.iter().map(|c| c / scale).collect(),
    }
}

fn luminance(v: &[f64]) -> f64 {
    let c = |i: usize| v.get(i).copied().unwrap_or(0.0).clamp(0.0, 1.0);
    if v.len() >= 3 {
        0.25 * c(0) + 0.5 * c(1) + 0.25 * c(2)
    } else {
        c(0)
    }
}

/// The index of window texel (x, y) in a top-down image.
fn row_major(w: u32, h: u32, x: u32, y: u32) -> usize {
    ((h - 1 - y) * w + x) as usize
}

/// The "open" marker: a magenta and black checker.
fn checker(x: u32, y: u32) -> [u8; 4] {
    if (x + y).is_multiple_of(2) {
        [255, 0, 255, 255]
    } else {
        [0, 0, 0, 255]
    }
}

/// One image of a plane from per-texel values (`None`: open).
fn write_one(
    dir: &Path,
    name: &str,
    kind: Kind,
    plane: &Plane,
    value: &impl Fn(usize) -> Option<Vec<f64>>,
) -> io::Result<PathBuf> {
    let (w, h) = (plane.width, plane.height);
    let channels = plane.channels();
    match kind {
        Kind::Png { .. } => {
            let mut rgba = vec![0u8; (w * h * 4) as usize];
            for y in 0..h {
                for x in 0..w {
                    let i = (y * w + x) as usize;
                    let px = match value(i) {
                        None => checker(x, y),
                        Some(v) => {
                            let u = to_unit(kind, &v);
                            let b = |c: f64| (c * 255.0).round() as u8;
                            if channels >= 3 {
                                [b(u[0]), b(u[1]), b(u[2]), 255]
                            } else {
                                [b(u[0]), b(u[0]), b(u[0]), 255]
                            }
                        }
                    };
                    let o = row_major(w, h, x, y);
                    rgba[o * 4..o * 4 + 4].copy_from_slice(&px);
                }
            }
            write_png(dir, name, w, h, rgba)
        }
        Kind::Exr { .. } => {
            let pixels: Vec<[f32; 4]> = (0..h)
                .flat_map(|row| (0..w).map(move |x| (x, h - 1 - row)))
                .map(|(x, y)| match value((y * w + x) as usize) {
                    None if channels == 1 => [f32::NAN; 4],
                    None => {
                        let c = checker(x, y);
                        [c[0] as f32 / 255.0, 0.0, c[2] as f32 / 255.0, 1.0]
                    }
                    Some(v) => {
                        let u = to_unit(kind, &v);
                        let c = |i: usize| u.get(i).copied().unwrap_or(1.0) as f32;
                        [c(0), c(1), c(2), c(3)]
                    }
                })
                .collect();
            write_exr(dir, name, w, h, channels, pixels)
        }
    }
}

fn io_error(e: impl std::fmt::Display, path: &Path) -> io::Error {
    io::Error::other(format!("{}: {e}", path.display()))
}

/// Writes through `<name>.tmp.<ext>` and renames it to `<name>.<ext>`.
fn atomic(
    dir: &Path,
    name: &str,
    ext: &str,
    write: impl FnOnce(&Path) -> io::Result<()>,
) -> io::Result<PathBuf> {
    let path = dir.join(format!("{name}.{ext}"));
    let tmp = dir.join(format!("{name}.tmp.{ext}"));
    if let Err(e) = write(&tmp) {
        let _ = std::fs::remove_file(&tmp);
        return Err(e);
    }
    std::fs::rename(&tmp, &path)?;
    Ok(path)
}

fn write_png(dir: &Path, name: &str, w: u32, h: u32, rgba: Vec<u8>) -> io::Result<PathBuf> {
    atomic(dir, name, "png", |tmp| {
        let img = image::RgbaImage::from_raw(w, h, rgba)
            .ok_or_else(|| io_error("pixel buffer does not match the size", tmp))?;
        img.save_with_format(tmp, image::ImageFormat::Png)
            .map_err(|e| io_error(e, tmp))
    })
}

fn write_exr(
    dir: &Path,
    name: &str,
    w: u32,
    h: u32,
    channels: usize,
    pixels: Vec<[f32; 4]>,
) -> io::Result<PathBuf> {
    use exr::prelude::*;
    let size = (w as usize, h as usize);
    let at = move |p: Vec2<usize>| pixels[p.1 * size.0 + p.0];
    atomic(dir, name, "exr", |tmp| {
        let result = if channels == 1 {
            let image = Image::from_channels(
                size,
                SpecificChannels::build()
                    .with_channel("Y")
                    .with_pixel_fn(|p| (at(p)[0],)),
            );
            image.write().to_file(tmp)
        } else {
            write_rgba_file(tmp, size.0, size.1, |x, y| {
                let c = at(Vec2(x, y));
                (c[0], c[1], c[2], c[3])
            })
        };
        result.map_err(|e| io_error(e, tmp))
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use umbra_cases::ir::{Format, Image, Observation, ReadBuffer, Texels};
    use umbra_oracle::range::Range;
    use umbra_oracle::rule::Rule;

    /// A 2x2 RGBA8 plane: bottom row red and green (exact), top-left blue (exact), top-right
    /// open between 0 and 255 in every channel.
    fn expected() -> ExpectedReadback {
        let exact = |c: [f64; 4]| umbra_oracle::store::Texel::exact(c.map(Range::exact));
        let mut plane = Plane::filled(Format::Rgba8, Aspect::Color, 2, 2, [Range::exact(0.0); 4]);
        plane.texels = vec![
            exact([255.0, 0.0, 0.0, 255.0]),
            exact([0.0, 255.0, 0.0, 255.0]),
            exact([0.0, 0.0, 255.0, 255.0]),
            umbra_oracle::store::Texel {
                rules: umbra_oracle::rule::Rules::one(Rule::BlendPrecision),
                ..umbra_oracle::store::Texel::exact([Range::new(0.0, 255.0); 4])
            },
        ];
        ExpectedReadback {
            command: 0,
            buffer: ReadBuffer::Color,
            format: Format::Rgba8,
            plane,
            optional: false,
        }
    }

    /// A 2x2 RGBA8 colour read-back of command 0 holding `texels`.
    fn rgba8_2x2(texels: Vec<u32>) -> Readback {
        Readback {
            command: 0,
            buffer: ReadBuffer::Color,
            format: Format::Rgba8,
            image: Image {
                width: 2,
                height: 2,
                channels: 4,
                texels: Texels::Unorm(texels),
            },
            observed: Observation::Stored,
        }
    }

    #[test]
    fn png_images_are_top_down_mark_open_texels_and_flag_mismatches() {
        let dir = std::env::temp_dir().join(format!("umbra-images-{}", std::process::id()));
        // Actual: red is wrong (black) at (0, 0); the others allowed.
        let actual = rgba8_2x2(vec![
            0, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255, 10, 20, 30, 255,
        ]);
        let paths = write_images(&dir, "t", &expected(), Some(&actual)).expect("written");
        assert_eq!(paths.len(), 6, "{paths:?}");
        assert!(paths.iter().all(|p| p.exists()));
        assert!(!dir.join("t-expected.tmp.png").exists());
        let read = |n: &str| image::open(dir.join(n)).expect("a PNG").to_rgba8();
        let e = read("t-expected.png");
        // Window (0, 0) (red) is the image's bottom-left: image row 1.
        assert_eq!(e.get_pixel(0, 1).0, [255, 0, 0, 255]);
        assert_eq!(e.get_pixel(1, 1).0, [0, 255, 0, 255]);
        assert_eq!(e.get_pixel(0, 0).0, [0, 0, 255, 255]);
        // Window (1, 1), open in [0, 255]: the middle, 127.5, shown as 128 (opaque).
        assert_eq!(e.get_pixel(1, 0).0, [128, 128, 128, 255]);
        assert_eq!(
            read("t-expected-alpha.png").get_pixel(1, 0).0,
            [128, 128, 128, 255]
        );
        assert_eq!(
            read("t-expected-alpha.png").get_pixel(0, 1).0,
            [255, 255, 255, 255]
        );
        // The open texel is marked by the checker's magenta ((1 + 1) even); the exact ones not.
        let open = read("t-open.png");
        assert_eq!(open.get_pixel(1, 0).0, [255, 0, 255, 255]);
        assert_eq!(open.get_pixel(0, 1).0, [0, 0, 0, 255]);
        let a = read("t-actual.png");
        assert_eq!(a.get_pixel(0, 1).0, [0, 0, 0, 255]);
        assert_eq!(a.get_pixel(1, 0).0, [10, 20, 30, 255]);
        let d = read("t-difference.png");
        assert_eq!(
            d.get_pixel(0, 1).0,
            [255, 0, 0, 255],
            "outside the allowed set"
        );
        for (x, y) in [(1, 1), (0, 0), (1, 0)] {
            let p = d.get_pixel(x, y).0;
            assert!(
                p[0] == p[1] && p[1] == p[2] && p[0] < 150,
                "dimmed grey: {p:?}"
            );
        }
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn translucent_actual_colour_is_shown_opaque_with_its_alpha_beside_it() {
        let dir = std::env::temp_dir().join(format!("umbra-images-a-{}", std::process::id()));
        let actual = rgba8_2x2(vec![
            200, 100, 50, 0, 0, 255, 0, 64, 0, 0, 255, 255, 1, 2, 3, 4,
        ]);
        write_images(&dir, "t", &expected(), Some(&actual)).expect("written");
        let read = |n: &str| image::open(dir.join(n)).expect("a PNG").to_rgba8();
        assert_eq!(read("t-actual.png").get_pixel(0, 1).0, [200, 100, 50, 255]);
        assert_eq!(read("t-actual-alpha.png").get_pixel(0, 1).0, [0, 0, 0, 255]);
        assert_eq!(
            read("t-actual-alpha.png").get_pixel(1, 1).0,
            [64, 64, 64, 255]
        );
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn depth_goes_to_a_one_channel_exr_and_a_wrong_size_is_refused() {
        let dir = std::env::temp_dir().join(format!("umbra-images-d-{}", std::process::id()));
        let mut plane = Plane::filled(
            Format::Depth24Stencil8,
            Aspect::Depth,
            3,
            1,
            [Range::exact(8388608.0); 4],
        );
        plane.texels[2].alternatives[0].value[0] = Range::new(0.0, 1.0);
        let e = ExpectedReadback {
            command: 1,
            buffer: ReadBuffer::Depth,
            format: Format::Depth24Stencil8,
            plane,
            optional: false,
        };
        let paths = write_images(&dir, "d", &e, None).expect("written");
        assert!(
            paths[0].extension().is_some_and(|x| x == "exr"),
            "{paths:?}"
        );
        let meta = exr::meta::MetaData::read_from_file(&paths[0], false).expect("an EXR");
        let names: Vec<String> = meta.headers[0]
            .channels
            .list
            .iter()
            .map(|c| c.name.to_string())
            .collect();
        assert_eq!(names, ["Y"]);
        let wrong = Readback {
            command: 1,
            buffer: ReadBuffer::Depth,
            format: Format::Depth24Stencil8,
            image: Image {
                width: 2,
                height: 1,
                channels: 1,
                texels: Texels::Unorm(vec![0, 0]),
            },
            observed: Observation::Stored,
        };
        let err = write_images(&dir, "d", &e, Some(&wrong)).expect_err("refused");
        assert!(err.to_string().contains("2x1x1"), "{err}");
        std::fs::remove_dir_all(&dir).ok();
    }
}
