//! Drawing the report's PNGs with plotters into memory, with the font shipped in
//! `generator/assets` (so a plot renders the same on any machine), then encoding PNG.

use super::ReportError;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::FontStyle;
use std::sync::Once;

/// DejaVu Sans, subset (see `assets/DejaVuSans-LICENSE.txt`).
static FONT: &[u8] = include_bytes!("../../assets/DejaVuSans-subset.ttf");

/// The family name plots use.
pub const FAMILY: &str = "sans-serif";

/// Registers the shipped font once per process.
pub fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // The font is compiled in and known to parse; an error here would be a build defect.
        let _ = plotters::style::register_font(FAMILY, FontStyle::Normal, FONT);
    });
}

/// An RGB canvas of `w × h` pixels that plotters draws into.
#[derive(Clone, Debug)]
pub struct Canvas {
    /// Width in pixels.
    pub w: u32,
    /// Height in pixels.
    pub h: u32,
    /// RGB8 pixels, row-major.
    pub rgb: Vec<u8>,
}

impl Canvas {
    /// A white canvas.
    pub fn new(w: u32, h: u32) -> Canvas {
        register_font();
        Canvas {
            w,
            h,
            rgb: vec![255; (w * h * 3) as usize],
        }
    }

    /// PNG bytes (8-bit RGB, deterministic: fixed compression, no timestamps).
    pub fn png(&self) -> Result<Vec<u8>, ReportError> {
        let mut out = Vec::new();
        {
            let mut enc = png::Encoder::new(&mut out, self.w, self.h);
            enc.set_color(png::ColorType::Rgb);
            enc.set_depth(png::BitDepth::Eight);
            // Plots are flat colour: per-line adaptive filters and the strongest deflate level
            // make them about 3× smaller than the defaults.
            enc.set_compression(png::Compression::Best);
            enc.set_adaptive_filter(png::AdaptiveFilterType::Adaptive);
            let mut writer = enc.write_header().map_err(png_err)?;
            writer.write_image_data(&self.rgb).map_err(png_err)?;
        }
        Ok(out)
    }
}

/// Line colours for successive series (colour-blind-safe Okabe–Ito palette).
pub const PALETTE: [RGBColor; 6] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
];

/// A perceptual colour ramp for v ∈ [0, 1] (viridis, 5 stops, linear between).
pub fn ramp(v: f64) -> RGBColor {
    const STOPS: [(f64, f64, f64); 5] = [
        (68.0, 1.0, 84.0),
        (59.0, 82.0, 139.0),
        (33.0, 145.0, 140.0),
        (94.0, 201.0, 98.0),
        (253.0, 231.0, 37.0),
    ];
    let v = if v.is_nan() { 0.0 } else { v.clamp(0.0, 1.0) } * 4.0;
    let i = (v as usize).min(3);
    let f = v - i as f64;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    let mix = |x: f64, y: f64| (x + (y - x) * f).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// Draws the chart's legend in the reports' one style (framed, translucent white).
pub fn legend<'a, DB, CT>(
    ch: &mut ChartContext<'a, DB, CT>,
    position: SeriesLabelPosition,
    font_size: u32,
) -> Result<(), ReportError>
where
    DB: DrawingBackend + 'a,
    CT: plotters::coord::CoordTranslate,
{
    ch.configure_series_labels()
        .position(position)
        .label_font((FAMILY, font_size))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()
        .map_err(err)
}

/// A plotters error as a [`ReportError::Plot`].
pub fn err<E: std::fmt::Debug>(e: E) -> ReportError {
    ReportError::Plot(format!("plot: {e:?}"))
}

/// A PNG encoder error as a [`ReportError::Plot`].
fn png_err(e: png::EncodingError) -> ReportError {
    ReportError::Plot(e.to_string())
}

/// Shortest readable label for a log axis value.
pub fn sci(v: &f64) -> String {
    if *v == 0.0 {
        "0".into()
    } else if (1e-2..1e3).contains(&v.abs()) {
        let s = format!("{v:.3}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        format!("{v:.0e}")
    }
}

/// A `w × h` canvas with `paint` drawn on it: the canvas, its drawing area and the final
/// `present` every plot repeats.
pub fn draw(
    w: u32,
    h: u32,
    paint: impl FnOnce(&Area<'_>) -> Result<(), ReportError>,
) -> Result<Canvas, ReportError> {
    let mut c = Canvas::new(w, h);
    {
        let root = BitMapBackend::with_buffer(&mut c.rgb, (w, h)).into_drawing_area();
        paint(&root)?;
        root.present().map_err(err)?;
    }
    Ok(c)
}

/// A drawing area of a canvas (the whole canvas or a panel of it).
pub type Area<'a> = DrawingArea<BitMapBackend<'a>, Shift>;

/// The frame of a report chart on `area`: its caption (in the shipped font at `caption_size`),
/// the margin and the x and y label areas; the caller builds the coordinates on it.
pub fn frame<'a, 'b>(
    area: &'a Area<'b>,
    caption: impl AsRef<str>,
    caption_size: u32,
    margin: u32,
    (x_labels, y_labels): (u32, u32),
) -> ChartBuilder<'a, 'b, BitMapBackend<'b>> {
    let mut b = ChartBuilder::on(area);
    b.caption(caption, (FAMILY, caption_size))
        .margin(margin)
        .x_label_area_size(x_labels)
        .y_label_area_size(y_labels);
    b
}
