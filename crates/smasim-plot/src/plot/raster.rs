//! The PNG side: plotters' bitmap backend with better text and smooth lines, and PNG encoding.
//!
//! plotters 0.3.7 draws `ab_glyph` text with each glyph's left side bearing dropped and its pen
//! position rounded, so letters wobble ("ambien t"), and at a different size and baseline than its
//! SVG backend. [`Raster`] wraps the bitmap backend and draws text itself with `ab_glyph`: glyphs
//! at sub-pixel pen positions with kerning, the em size and baselines of the SVG backend
//! (`font-size = size / 1.24`, `dy` of 0.76 em / 0.5 ex / −0.5 ex for top / centre / bottom), so the
//! PNG looks like the SVG. The bitmap backend's lines and circles have jagged edges, so [`Raster`]
//! draws those too, anti-aliased: each pixel is covered by how far its centre lies inside the
//! stroke (round caps and joins). Rectangles and everything else are passed through.

use std::collections::HashMap;
use std::sync::OnceLock;

use ab_glyph::{point, Font, FontRef, PxScale, ScaleFont};
use plotters::prelude::BitMapBackend;
use plotters_backend::text_anchor::{HPos, VPos};
use plotters_backend::{
    BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingBackend, DrawingErrorKind,
};

/// plotters' SVG backend writes `font-size` as the style size divided by this.
const SVG_SIZE_PER_EM: f64 = 1.24;

struct Metrics {
    font: FontRef<'static>,
    /// ab_glyph scales fonts by ascent − descent; this is that height in ems.
    height_per_em: f64,
    /// x-height in ems (SVG's `ex`).
    x_height: f64,
}

/// Parsed once: there is one font, the embedded one.
fn metrics(bytes: &'static [u8]) -> Option<&'static Metrics> {
    static METRICS: OnceLock<Option<Metrics>> = OnceLock::new();
    METRICS
        .get_or_init(|| {
            let font = FontRef::try_from_slice(bytes).ok()?;
            let upem = font.units_per_em()? as f64;
            let height_per_em = font.height_unscaled() as f64 / upem;
            let x_height = font
                .outline(font.glyph_id('x'))
                .map(|o| (o.bounds.max.y - o.bounds.min.y).abs() as f64 / upem)
                .unwrap_or(0.55);
            Some(Metrics {
                font,
                height_per_em,
                x_height,
            })
        })
        .as_ref()
}

/// The bitmap backend's error.
type BitmapError = <BitMapBackend<'static> as DrawingBackend>::ErrorType;

/// Bitmap backend with proper text and smooth lines.
pub(super) struct Raster<'a> {
    inner: BitMapBackend<'a>,
    metrics: &'static Metrics,
}

impl<'a> Raster<'a> {
    /// `None` if the font cannot be parsed.
    pub(super) fn new(inner: BitMapBackend<'a>, font: &'static [u8]) -> Option<Self> {
        Some(Raster {
            inner,
            metrics: metrics(font)?,
        })
    }

    fn em(&self, size: f64) -> f64 {
        size / SVG_SIZE_PER_EM
    }

    fn scale(&self, size: f64) -> PxScale {
        PxScale::from((self.em(size) * self.metrics.height_per_em) as f32)
    }

    /// Strokes a polyline of the style's width with round caps and joins, anti-aliased. Points are
    /// pixel centres; a line of even width is moved half a pixel so that it covers whole pixels
    /// (as the bitmap backend's own lines do) instead of smearing over one more.
    fn stroke<S: BackendStyle>(
        &mut self,
        points: &[BackendCoord],
        style: &S,
    ) -> Result<(), DrawingErrorKind<BitmapError>> {
        let color = style.color();
        if color.alpha == 0.0 || points.is_empty() {
            return Ok(());
        }
        let width = style.stroke_width().max(1);
        let half = width as f64 / 2.0;
        let shift = if width.is_multiple_of(2) { 0.5 } else { 0.0 };
        let p: Vec<(f64, f64)> = points
            .iter()
            .map(|&(x, y)| (x as f64 + shift, y as f64 + shift))
            .collect();
        let mut coverage = Coverage::default();
        if p.len() == 1 {
            stroke_segment(&mut coverage, p[0], p[0], half);
        }
        for w in p.windows(2) {
            stroke_segment(&mut coverage, w[0], w[1], half);
        }
        self.paint(coverage, color)
    }

    /// Blends `color` into every covered pixel once, by its coverage.
    fn paint(
        &mut self,
        coverage: Coverage,
        color: BackendColor,
    ) -> Result<(), DrawingErrorKind<BitmapError>> {
        let (w, h) = self.inner.get_size();
        for ((x, y), c) in coverage.0 {
            if x < 0 || y < 0 || x as u32 >= w || y as u32 >= h {
                continue;
            }
            self.inner.draw_pixel(
                (x, y),
                BackendColor {
                    alpha: color.alpha * c.min(1.0) as f64,
                    rgb: color.rgb,
                },
            )?;
        }
        Ok(())
    }

    /// Advance width of `text` in pixels.
    fn advance(&self, text: &str, scale: PxScale) -> f32 {
        let font = self.metrics.font.as_scaled(scale);
        let mut x = 0.0;
        let mut prev = None;
        for c in text.chars() {
            let id = font.glyph_id(c);
            if let Some(p) = prev {
                x += font.kern(p, id);
            }
            x += font.h_advance(id);
            prev = Some(id);
        }
        x
    }
}

impl DrawingBackend for Raster<'_> {
    type ErrorType = BitmapError;

    fn get_size(&self) -> (u32, u32) {
        self.inner.get_size()
    }

    fn ensure_prepared(&mut self) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.ensure_prepared()
    }

    fn present(&mut self) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.present()
    }

    fn draw_pixel(
        &mut self,
        point: BackendCoord,
        color: BackendColor,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.draw_pixel(point, color)
    }

    fn draw_line<S: BackendStyle>(
        &mut self,
        from: BackendCoord,
        to: BackendCoord,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.stroke(&[from, to], style)
    }

    fn draw_rect<S: BackendStyle>(
        &mut self,
        upper_left: BackendCoord,
        bottom_right: BackendCoord,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.draw_rect(upper_left, bottom_right, style, fill)
    }

    fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        let points: Vec<BackendCoord> = path.into_iter().collect();
        self.stroke(&points, style)
    }

    fn draw_circle<S: BackendStyle>(
        &mut self,
        center: BackendCoord,
        radius: u32,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        let color = style.color();
        if color.alpha == 0.0 {
            return Ok(());
        }
        let (r, half) = (radius as f64, style.stroke_width().max(1) as f64 / 2.0);
        let reach = r + half + 1.0;
        let (cx, cy) = (center.0 as f64, center.1 as f64);
        let mut coverage = Coverage::default();
        for y in (cy - reach).floor() as i32..=(cy + reach).ceil() as i32 {
            for x in (cx - reach).floor() as i32..=(cx + reach).ceil() as i32 {
                let d = (x as f64 - cx).hypot(y as f64 - cy);
                let c = if fill {
                    r + 0.5 - d
                } else {
                    half + 0.5 - (d - r).abs()
                };
                coverage.add((x, y), c);
            }
        }
        self.paint(coverage, color)
    }

    fn fill_polygon<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        vert: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.fill_polygon(vert, style)
    }

    fn blit_bitmap(
        &mut self,
        pos: BackendCoord,
        (iw, ih): (u32, u32),
        src: &[u8],
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.blit_bitmap(pos, (iw, ih), src)
    }

    fn estimate_text_size<S: BackendTextStyle>(
        &self,
        text: &str,
        style: &S,
    ) -> Result<(u32, u32), DrawingErrorKind<Self::ErrorType>> {
        let scale = self.scale(style.size());
        let w = self.advance(text, scale).ceil().max(0.0) as u32;
        Ok((w, scale.y.ceil() as u32))
    }

    fn draw_text<S: BackendTextStyle>(
        &mut self,
        text: &str,
        style: &S,
        pos: BackendCoord,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        let color = style.color();
        if color.alpha == 0.0 || text.is_empty() {
            return Ok(());
        }
        let em = self.em(style.size());
        let scale = self.scale(style.size());
        let width = self.advance(text, scale);
        let anchor = style.anchor();
        let x0 = match anchor.h_pos {
            HPos::Left => 0.0,
            HPos::Center => -width / 2.0,
            HPos::Right => -width,
        };
        let baseline = match anchor.v_pos {
            VPos::Top => 0.76 * em,
            VPos::Center => 0.5 * self.metrics.x_height * em,
            VPos::Bottom => -0.5 * self.metrics.x_height * em,
        } as f32;
        let transform = style.transform();
        let (w, h) = self.inner.get_size();

        let font = self.metrics.font.as_scaled(scale);
        let mut pen = x0;
        let mut prev = None;
        let mut pixels: Vec<(BackendCoord, f32)> = Vec::new();
        for c in text.chars() {
            let id = font.glyph_id(c);
            if let Some(p) = prev {
                pen += font.kern(p, id);
            }
            prev = Some(id);
            let glyph = id.with_scale_and_position(scale, point(pen, baseline));
            pen += font.h_advance(id);
            let Some(outline) = font.outline_glyph(glyph) else {
                continue;
            };
            let b = outline.px_bounds();
            outline.draw(|gx, gy, coverage| {
                let (tx, ty) =
                    transform.transform(b.min.x as i32 + gx as i32, b.min.y as i32 + gy as i32);
                pixels.push(((pos.0 + tx, pos.1 + ty), coverage.min(1.0)));
            });
        }
        for ((x, y), coverage) in pixels {
            if coverage <= 0.0 || x < 0 || y < 0 || x as u32 >= w || y as u32 >= h {
                continue;
            }
            self.inner.draw_pixel(
                (x, y),
                BackendColor {
                    alpha: color.alpha * coverage as f64,
                    rgb: color.rgb,
                },
            )?;
        }
        Ok(())
    }
}

/// How much of each pixel a shape covers (0–1); where pieces of one shape overlap, the most.
#[derive(Default)]
struct Coverage(HashMap<(i32, i32), f32>);

impl Coverage {
    fn add(&mut self, p: (i32, i32), c: f64) {
        if c > 0.0 {
            let c = c.min(1.0) as f32;
            let e = self.0.entry(p).or_insert(0.0);
            *e = e.max(c);
        }
    }
}

/// Adds the pixels within `half` (+ ½ for the edge ramp) of segment a–b, row by row over the band
/// where they can lie.
fn stroke_segment(cov: &mut Coverage, a: (f64, f64), b: (f64, f64), half: f64) {
    let reach = half + 0.5;
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let len2 = dx * dx + dy * dy;
    let (x_min, x_max) = (a.0.min(b.0) - reach, a.0.max(b.0) + reach);
    let (y_min, y_max) = (a.1.min(b.1) - reach, a.1.max(b.1) + reach);
    let len = len2.sqrt();
    for y in y_min.floor() as i32..=y_max.ceil() as i32 {
        let yf = y as f64;
        // Within `reach` of the infinite line: |dy·(x−ax) − dx·(y−ay)| ≤ reach·len.
        let (mut lo, mut hi) = (x_min, x_max);
        if dy.abs() > 1e-9 {
            let x0 = a.0 + dx * (yf - a.1) / dy;
            let w = reach * len / dy.abs();
            lo = lo.max(x0 - w);
            hi = hi.min(x0 + w);
        }
        for x in lo.floor() as i32..=hi.ceil() as i32 {
            let (px, py) = (x as f64 - a.0, yf - a.1);
            let t = if len2 > 0.0 {
                ((px * dx + py * dy) / len2).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let d = (px - t * dx).hypot(py - t * dy);
            cov.add((x, y), half + 0.5 - d);
        }
    }
}

/// Encodes an RGB image as PNG, tagged at `dpi` so that it prints at the intended size.
pub(super) fn encode_png(rgb: &[u8], w: u32, h: u32, dpi: f64) -> Result<Vec<u8>, String> {
    let mut out = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut out, w, h);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        // Per-row filter choice halves the size of these mostly flat images at no cost in time.
        enc.set_adaptive_filter(png::AdaptiveFilterType::Adaptive);
        let ppm = (dpi / 0.0254).round() as u32;
        enc.set_pixel_dims(Some(png::PixelDimensions {
            xppu: ppm,
            yppu: ppm,
            unit: png::Unit::Meter,
        }));
        let mut writer = enc.write_header().map_err(|e| e.to_string())?;
        writer.write_image_data(rgb).map_err(|e| e.to_string())?;
        writer.finish().map_err(|e| e.to_string())?;
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plot::FONT_BYTES;
    use plotters::prelude::*;
    use plotters::style::text_anchor::Pos;

    /// Rows and columns holding ink after drawing `text` at (100, 50) with the given anchor.
    fn ink(text: &str, h: HPos, v: VPos) -> ((usize, usize), (usize, usize)) {
        let (w, ht) = (200usize, 100usize);
        let mut buf = vec![255u8; w * ht * 3];
        {
            let raster = Raster::new(BitMapBackend::with_buffer(&mut buf, (200, 100)), FONT_BYTES);
            let root = raster.unwrap().into_drawing_area();
            let style = TextStyle::from(("sans-serif", 40.0).into_font()).pos(Pos::new(h, v));
            root.draw_text(text, &style, (100, 50)).unwrap();
        }
        let dark = |x: usize, y: usize| buf[(y * w + x) * 3] < 128;
        let rows: Vec<usize> = (0..ht).filter(|&y| (0..w).any(|x| dark(x, y))).collect();
        let cols: Vec<usize> = (0..w).filter(|&x| (0..ht).any(|y| dark(x, y))).collect();
        (
            (rows[0], rows[rows.len() - 1]),
            (cols[0], cols[cols.len() - 1]),
        )
    }

    #[test]
    fn text_is_placed_by_its_anchor() {
        super::super::ensure_font().unwrap();
        // Centred lower-case text straddles the anchor (x-height centred, like SVG's 0.5ex).
        let ((top, bottom), (left, right)) = ink("xxxx", HPos::Center, VPos::Center);
        assert!(
            top < 50 && bottom > 50 && (top + bottom).abs_diff(100) <= 3,
            "{top}..{bottom}"
        );
        assert!((left + right).abs_diff(200) <= 3, "{left}..{right}");
        // Top-anchored capitals hang just below the anchor; right-anchored text ends at it
        let ((top, _), (_, right)) = ink("HH", HPos::Right, VPos::Top);
        assert!((50..=56).contains(&top), "{top}");
        assert!((92..=100).contains(&right), "{right}"); // less the side bearing
    }
}
