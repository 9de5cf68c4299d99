//! Plain input types shared by the figure functions. They own their data (`Vec<f64>`) so a caller
//! can build them from table columns without lifetimes; copying a few thousand points per figure
//! costs nothing next to rendering.

/// An axis title: a quantity and its unit, rendered as "name (unit)".
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Axis {
    /// The quantity, e.g. "lag time τ".
    pub name: String,
    /// Its unit, e.g. "s" or "cm²". Empty for a dimensionless quantity (a probability): then only
    /// the name is printed.
    pub unit: String,
}

impl Axis {
    /// An axis title with a unit.
    pub fn new(name: impl Into<String>, unit: impl Into<String>) -> Self {
        Self {
            name: name.into(),
            unit: unit.into(),
        }
    }
    /// A dimensionless quantity (probability, fraction, count).
    pub fn dimensionless(name: impl Into<String>) -> Self {
        Self::new(name, "")
    }
    /// The text drawn on the axis.
    pub fn title(&self) -> String {
        if self.unit.is_empty() {
            self.name.clone()
        } else {
            format!("{} ({})", self.name, self.unit)
        }
    }
}

/// A labelled y(x) line. Points where x or y is not finite are skipped (the line is broken
/// there rather than drawn through the gap).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Series {
    /// Legend entry; empty = not in the legend.
    pub label: String,
    /// Abscissae.
    pub x: Vec<f64>,
    /// Ordinates, same length as `x`.
    pub y: Vec<f64>,
}

impl Series {
    /// A series from two columns.
    pub fn new(label: impl Into<String>, x: Vec<f64>, y: Vec<f64>) -> Self {
        Self {
            label: label.into(),
            x,
            y,
        }
    }
}

/// How the uncertainty of an [`ErrorSeries`] is drawn.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum IntervalStyle {
    /// Vertical whiskers at every point.
    #[default]
    Bars,
    /// A translucent band between the lower and upper curves (e.g. a Wilson interval along a
    /// swept parameter).
    Band,
}

/// A y(x) series with an interval per point. Intervals are absolute bounds, not +-errors,
/// because binomial intervals (Wilson, Clopper-Pearson) are asymmetric.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ErrorSeries {
    /// Legend entry; empty = not in the legend.
    pub label: String,
    /// Abscissae.
    pub x: Vec<f64>,
    /// Central values.
    pub y: Vec<f64>,
    /// Lower bounds (same length as `y`); NaN = no interval at that point.
    pub lower: Vec<f64>,
    /// Upper bounds (same length as `y`); NaN = no interval at that point.
    pub upper: Vec<f64>,
    /// Whiskers or band.
    pub interval: IntervalStyle,
}

impl ErrorSeries {
    /// A series with asymmetric bounds.
    pub fn new(
        label: impl Into<String>,
        x: Vec<f64>,
        y: Vec<f64>,
        lower: Vec<f64>,
        upper: Vec<f64>,
    ) -> Self {
        Self {
            label: label.into(),
            x,
            y,
            lower,
            upper,
            interval: IntervalStyle::Bars,
        }
    }
    /// A series with symmetric errors `y +- err` (standard errors, standard deviations).
    pub fn symmetric(label: impl Into<String>, x: Vec<f64>, y: Vec<f64>, err: &[f64]) -> Self {
        let lower = y.iter().zip(err).map(|(y, e)| y - e).collect();
        let upper = y.iter().zip(err).map(|(y, e)| y + e).collect();
        Self::new(label, x, y, lower, upper)
    }
    /// A series without intervals.
    pub fn plain(label: impl Into<String>, x: Vec<f64>, y: Vec<f64>) -> Self {
        let n = y.len();
        Self::new(label, x, y, vec![f64::NAN; n], vec![f64::NAN; n])
    }
    /// Draw the interval as a band instead of whiskers.
    pub fn band(mut self) -> Self {
        self.interval = IntervalStyle::Band;
        self
    }
}

/// Where a legend goes inside the plotting area.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum Corner {
    /// The corner with the fewest data points under it.
    #[default]
    Auto,
    /// Upper left.
    UpperLeft,
    /// Upper right.
    UpperRight,
    /// Lower left.
    LowerLeft,
    /// Lower right.
    LowerRight,
}
