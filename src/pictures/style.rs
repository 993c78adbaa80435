//! What every picture shares: a plotted point as the SVG records it, lengths at a scale, and the zero line's style.

use plotters::prelude::*;
use serde::{Deserialize, Serialize};

/// One plotted point as the SVG records it, so a figure can be checked against its
/// table without reading pixels. An empty mean is a point that was not drawn.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DataPoint {
    pub series: String,
    /// Infinite for k = ∞, written `"inf"`: a point with no place on the axis, drawn
    /// as a dashed level across the chart.
    #[serde(with = "x_value")]
    pub x: f64,
    pub mean: Option<f64>,
    pub ci_low: Option<f64>,
    pub ci_high: Option<f64>,
    /// The trials behind the point, drawn beside its bar (`plot --trials`); for an
    /// increase, each treatment trial minus the baseline's mean.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub trials: Vec<f64>,
}

/// A point's x in the SVG's data: a number, or `"inf"`, which JSON has no number for.
mod x_value {
    use serde::{Deserialize, Deserializer, Serializer};

    pub fn serialize<S: Serializer>(x: &f64, s: S) -> Result<S::Ok, S::Error> {
        if x.is_infinite() {
            s.serialize_str("inf")
        } else {
            s.serialize_f64(*x)
        }
    }

    #[derive(Deserialize)]
    #[serde(untagged)]
    enum X {
        Number(f64),
        Text(String),
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
        match X::deserialize(d)? {
            X::Number(x) => Ok(x),
            X::Text(t) if t == "inf" => Ok(f64::INFINITY),
            X::Text(t) => Err(serde::de::Error::custom(format!("x '{t}' is not a number"))),
        }
    }
}

/// Lengths given in SVG pixels, in the backend's pixels: `s` of them to one SVG pixel.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Scale(pub f64);

impl Scale {
    pub fn px(self, v: f64) -> i32 {
        (v * self.0).round() as i32
    }

    /// A line width: at least one pixel, however small the scale.
    pub fn stroke(self, v: f64) -> u32 {
        (v * self.0).round().max(1.0) as u32
    }
}

/// The line an increase is read against, in the chart and in the legend.
pub(crate) fn zero_style(sc: Scale) -> ShapeStyle {
    RGBColor(70, 70, 70).stroke_width(sc.stroke(1.5))
}
