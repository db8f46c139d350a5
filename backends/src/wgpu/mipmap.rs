//! glGenerateMipmap emulated (wgpu has none): level `l` is rendered from level `l - 1`, each
//! texel the binary32 mean `(a + b + c + d) * 0.25` of the 2x2 texels `(2x + i, 2y + j)` (GL
//! coordinates) of the level above, indices clamped to that level (odd and 1-wide sizes). GL
//! leaves the filter to the implementation (GL 4.6 §8.14.4, the oracle's MipmapFilter rule).

use super::pass::{self, Call, ColorTarget};
use super::pipeline::PipelineKey;
use super::resources::{Image, ImageRef};
use super::run::{BindRes, Run, Step, Uniforms};
use super::shader::{BindKind, Builder};

const BOX: &str = "
fn at(q: vec2<i32>) -> vec4<f32> {
    let s = vec2<i32>(textureDimensions(b1));
    let c = clamp(q, vec2<i32>(0), s - 1);
    return textureLoad(b1, vec2<i32>(c.x, s.y - 1 - c.y), 0);
}
@fragment fn fs(in: V) -> @location(0) vec4<f32> {
    let p = 2 * gl_pixel(in.pos);
    return (at(p) + at(p + vec2<i32>(1, 0)) + at(p + vec2<i32>(0, 1)) + at(p + vec2<i32>(1, 1))) * 0.25;
}
";

/// Fills levels 1.. of texture `t` from level 0.
pub fn generate(run: &mut Run, t: u32) -> Step {
    let desc = &run.scene.textures[t as usize];
    if !desc.format.is_color() {
        return Err(format!(
            "GenerateMipmap of {:?} texture {t}: the emulation renders colour only",
            desc.format
        ));
    }
    let tex = run.res.tex(Image::Texture(t));
    if !tex.renderable {
        return Err(format!(
            "GenerateMipmap of texture {t}: {:?} is not renderable on this adapter",
            tex.ir_format
        ));
    }
    let format = tex.format;
    for level in 1..desc.levels {
        let src = ImageRef {
            image: Image::Texture(t),
            level: level - 1,
        };
        let dst = ImageRef {
            image: Image::Texture(t),
            level,
        };
        let (w, h) = run.res.size(dst);
        let mut m = Builder::new();
        m.bind(BindKind::Float { filterable: false });
        m.push(BOX);
        let p = run.cache.get(
            &run.gpu.device,
            PipelineKey::one_target(m.finish(), format, wgpu::ColorWrites::ALL),
        )?;
        let mut u = Uniforms::default();
        u.set_framebuffer_height(h);
        let ub = run.uniform_buffer(&u);
        let bg = run.bind_group(
            &p.layout,
            &ub,
            &[BindRes::View(src, wgpu::TextureAspect::All)],
        );
        let vb = run.fullscreen(0.0);
        let mut enc = run.encoder();
        pass::encode(
            &mut enc,
            &[Some(ColorTarget {
                view: run.res.view(dst, wgpu::TextureAspect::All),
                load: wgpu::LoadOp::Load,
            })],
            None,
            Some(Call::full_target(&p.pipeline, &bg, &vb, w, h)),
        );
        run.submit(enc);
    }
    Ok(None)
}
