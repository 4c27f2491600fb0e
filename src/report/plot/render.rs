//! Rendering a [`Figure`]: drawn once as SVG and once at [`SUPERSAMPLE`] times its size into an
//! RGB buffer, which is averaged down (smooth lines) and encoded as PNG with the `png` crate.

use super::draw::draw;
use super::figure::{Figure, Rendered};
use super::style::{Px, SUPERSAMPLE, ensure_fonts};
use crate::error::{Error, Result};
use plotters::prelude::*;

impl Figure {
    /// Renders the figure as PNG and SVG.
    ///
    /// # Errors
    /// [`Error::InvalidInput`] for a figure without panels or smaller than 200 x 200 px, or if
    /// drawing fails.
    ///
    /// # Example
    /// ```
    /// use chainacc::report::plot::{Dash, Figure, Panel, Series};
    /// let points = vec![(0.0, Some(1.0)), (0.5, None), (1.0, Some(2.0))]; // None: a gap
    /// let series = Series { name: "joint1".into(), color: [0, 114, 178], dash: Dash::Solid, right_axis: false, points };
    /// let panel = Panel { y_label: "q [deg]".into(), series: vec![series], ..Default::default() };
    /// let fig = Figure { title: "tiny".into(), x_label: "s [m]".into(), width: 300, height: 200, columns: 1, panels: vec![panel] };
    /// let r = fig.render().unwrap();
    /// assert!(r.png.starts_with(b"\x89PNG\r\n\x1a\n"));
    /// assert!(r.svg.starts_with("<svg"));
    /// assert!(Figure { width: 100, ..fig }.render().is_err()); // smaller than 200 x 200 px
    /// ```
    pub fn render(&self) -> Result<Rendered> {
        if self.panels.is_empty() || self.columns == 0 || self.width < 200 || self.height < 200 {
            return Err(Error::InvalidInput(format!(
                "figure '{}': no panels or smaller than 200 x 200 px",
                self.title
            )));
        }
        ensure_fonts();
        let err = |e: String| Error::InvalidInput(format!("figure '{}': {e}", self.title));
        let mut svg = String::new();
        {
            let root =
                SVGBackend::with_string(&mut svg, (self.width, self.height)).into_drawing_area();
            draw(&root, self, Px::SVG).map_err(|e| err(e.to_string()))?;
            root.present().map_err(|e| err(e.to_string()))?;
        }
        // The layout used DejaVu Sans metrics: ask SVG viewers for it, or the similar Verdana.
        let svg = svg.replace(
            "font-family=\"sans-serif\"",
            "font-family=\"DejaVu Sans, Verdana, sans-serif\"",
        );
        let k = SUPERSAMPLE;
        let (bw, bh) = (self.width * k, self.height * k);
        let mut big = vec![0u8; bw as usize * bh as usize * 3];
        {
            let root = BitMapBackend::with_buffer(&mut big, (bw, bh)).into_drawing_area();
            draw(&root, self, Px::BITMAP).map_err(|e| err(e.to_string()))?;
            root.present().map_err(|e| err(e.to_string()))?;
        }
        let rgb = downsample(&big, self.width as usize, self.height as usize, k as usize);
        let png = encode_png(&rgb, self.width, self.height).map_err(|e| err(e.to_string()))?;
        Ok(Rendered {
            title: self.title.clone(),
            width: self.width,
            height: self.height,
            png,
            svg,
        })
    }
}

/// Averages `k` x `k` blocks of an RGB image of `w k` x `h k` pixels.
pub(super) fn downsample(big: &[u8], w: usize, h: usize, k: usize) -> Vec<u8> {
    let bw = w * k;
    let mut out = vec![0u8; w * h * 3];
    let n = (k * k) as u32;
    for y in 0..h {
        for x in 0..w {
            let mut acc = [0u32; 3];
            for dy in 0..k {
                let row = (y * k + dy) * bw;
                for dx in 0..k {
                    let i = (row + x * k + dx) * 3;
                    for c in 0..3 {
                        acc[c] += u32::from(big[i + c]);
                    }
                }
            }
            let o = (y * w + x) * 3;
            for c in 0..3 {
                out[o + c] = ((acc[c] + n / 2) / n) as u8;
            }
        }
    }
    out
}

pub(super) fn encode_png(
    rgb: &[u8],
    width: u32,
    height: u32,
) -> std::result::Result<Vec<u8>, png::EncodingError> {
    let mut out = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut out, width, height);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        enc.set_compression(png::Compression::Balanced);
        let mut w = enc.write_header()?;
        w.write_image_data(rgb)?;
        w.finish()?;
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::plot::{Dash, Marker, MarkerShape, Panel, Series};

    /// The PNG and the SVG draw a marker at one place: every pixel of the marker's colour in the
    /// PNG lies within the triangle's reach of the SVG polygon's centre, and they are many.
    #[test]
    fn png_and_svg_draw_the_marker_at_one_place() {
        let red = [230, 0, 0];
        let f = Figure {
            title: "marker".into(),
            x_label: "t [s]".into(),
            width: 400,
            height: 300,
            columns: 1,
            panels: vec![Panel {
                y_label: "v [m/s]".into(),
                series: vec![Series {
                    name: "line".into(),
                    color: [120, 120, 120],
                    dash: Dash::Solid,
                    right_axis: false,
                    points: vec![(0.0, Some(0.0)), (1.0, Some(1.0))],
                }],
                markers: vec![Marker {
                    x: 0.25,
                    y: 0.25,
                    shape: MarkerShape::Min,
                    color: red,
                    right_axis: false,
                    label: Some("min".into()),
                }],
                ..Default::default()
            }],
        };
        let r = f.render().unwrap();
        let poly = r
            .svg
            .lines()
            .find(|l| l.contains("<polygon") && l.contains("fill=\"#E60000\""))
            .expect("the marker's polygon");
        let pts: Vec<(f64, f64)> = poly
            .split("points=\"")
            .nth(1)
            .unwrap()
            .split('"')
            .next()
            .unwrap()
            .split_whitespace()
            .map(|p| {
                let (x, y) = p.split_once(',').unwrap();
                (x.parse().unwrap(), y.parse().unwrap())
            })
            .collect();
        assert_eq!(pts.len(), 3);
        let cx = pts.iter().map(|p| p.0).fold(f64::INFINITY, f64::min) / 2.0
            + pts.iter().map(|p| p.0).fold(f64::NEG_INFINITY, f64::max) / 2.0;
        let cy = pts.iter().map(|p| p.1).fold(f64::INFINITY, f64::min) / 2.0
            + pts.iter().map(|p| p.1).fold(f64::NEG_INFINITY, f64::max) / 2.0;
        // Min points down: two vertices at the top.
        let top = pts.iter().map(|p| p.1).fold(f64::INFINITY, f64::min);
        assert_eq!(pts.iter().filter(|p| p.1 == top).count(), 2);
        let mut dec = png::Decoder::new(std::io::Cursor::new(&r.png))
            .read_info()
            .unwrap();
        let mut buf = vec![0; dec.output_buffer_size().unwrap()];
        dec.next_frame(&mut buf).unwrap();
        let mut n = 0;
        for (i, p) in buf.chunks_exact(3).enumerate() {
            if p == red {
                let (x, y) = ((i % 400) as f64, (i / 400) as f64);
                assert!(
                    (x - cx).hypot(y - cy) <= 10.0,
                    "red at ({x}, {y}), marker at ({cx}, {cy})"
                );
                n += 1;
            }
        }
        assert!(n >= 40, "only {n} marker pixels in the PNG");
    }

    #[test]
    fn downsample_averages_blocks() {
        // 2 x 2 image of one black and three white pixels -> one pixel of 3/4 white.
        let big = [0, 0, 0, 255, 255, 255, 255, 255, 255, 255, 255, 255];
        assert_eq!(downsample(&big, 1, 1, 2), vec![191, 191, 191]);
    }

    #[test]
    fn a_figure_with_only_gaps_and_two_axes_renders() {
        let f = Figure {
            title: "gaps & <only>".into(),
            x_label: "s [m]".into(),
            width: 400,
            height: 300,
            columns: 1,
            panels: vec![Panel {
                y2_label: Some("right [mm]".into()),
                series: vec![
                    Series {
                        name: "j".into(),
                        color: [0, 0, 0],
                        dash: Dash::Dashed,
                        right_axis: false,
                        points: vec![(0.0, None), (1.0, None)],
                    },
                    Series {
                        name: "k".into(),
                        color: [0, 0, 0],
                        dash: Dash::Dotted,
                        right_axis: true,
                        points: vec![(0.0, Some(1.0)), (0.5, None), (1.0, Some(2.0))],
                    },
                ],
                ..Default::default()
            }],
        };
        let r = f.render().unwrap();
        assert!(r.svg.contains("gaps &amp; &lt;only&gt;"));
        assert!(r.png.starts_with(b"\x89PNG"));
    }
}
