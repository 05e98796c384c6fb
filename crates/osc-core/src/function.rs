//! Functions of one coordinate that drive the axes of a function-coupled joint (OpenSim's
//! `Constant`, `LinearFunction`, `SimmSpline`, `NaturalCubicSpline`, `PolynomialFunction`,
//! `MultiplierFunction`), each with its first and second derivatives.

use crate::error::ModelError;

/// `f(x)` with `f'` and `f''`, evaluated together.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FunctionValue {
    pub f: f64,
    pub df: f64,
    pub ddf: f64,
}

#[derive(Clone, Debug, PartialEq)]
pub enum CoordinateFunction {
    Constant(f64),
    /// `slope x + intercept`.
    Linear { slope: f64, intercept: f64 },
    /// A piecewise cubic through knots (SimmSpline or NaturalCubicSpline).
    Spline(CubicSpline),
    /// `Σ c_i x^(n−1−i)`: coefficients from the highest power down, as OpenSim writes them.
    Polynomial(Vec<f64>),
    /// `scale · inner(x)`.
    Multiplier { scale: f64, inner: Box<CoordinateFunction> },
}

impl CoordinateFunction {
    #[inline]
    pub fn eval(&self, x: f64) -> FunctionValue {
        match self {
            CoordinateFunction::Constant(c) => FunctionValue { f: *c, df: 0.0, ddf: 0.0 },
            CoordinateFunction::Linear { slope, intercept } => FunctionValue { f: slope * x + intercept, df: *slope, ddf: 0.0 },
            CoordinateFunction::Spline(s) => s.eval(x),
            CoordinateFunction::Polynomial(c) => {
                // Horner for p, p' and p'' together.
                let (mut p, mut dp, mut ddp) = (0.0, 0.0, 0.0);
                for &ci in c {
                    ddp = ddp * x + 2.0 * dp;
                    dp = dp * x + p;
                    p = p * x + ci;
                }
                FunctionValue { f: p, df: dp, ddf: ddp }
            }
            CoordinateFunction::Multiplier { scale, inner } => {
                let v = inner.eval(x);
                FunctionValue { f: scale * v.f, df: scale * v.df, ddf: scale * v.ddf }
            }
        }
    }

    /// True for functions whose value never changes (an axis they drive adds no motion).
    pub fn is_constant(&self) -> bool {
        match self {
            CoordinateFunction::Constant(_) => true,
            CoordinateFunction::Linear { slope, .. } => *slope == 0.0,
            CoordinateFunction::Multiplier { scale, inner } => *scale == 0.0 || inner.is_constant(),
            CoordinateFunction::Polynomial(c) => c.len() <= 1,
            CoordinateFunction::Spline(_) => false,
        }
    }
}

/// End conditions of a cubic spline through knots.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SplineEnds {
    /// Forsythe–Malcolm–Moler: the third derivative at each end matches that of the cubic
    /// through the four nearest knots (OpenSim's `SimmSpline`).
    Fmm,
    /// Zero second derivative at both ends (OpenSim's `NaturalCubicSpline`).
    Natural,
}

/// `s(x) = y_i + b_i dx + c_i dx² + d_i dx³` on `[x_i, x_{i+1}]`, `dx = x − x_i`; outside the
/// knots, the straight line with the end value and slope (as OpenSim's splines extrapolate).
#[derive(Clone, Debug, PartialEq)]
pub struct CubicSpline {
    x: Vec<f64>,
    y: Vec<f64>,
    b: Vec<f64>,
    c: Vec<f64>,
    d: Vec<f64>,
}

impl CubicSpline {
    /// Fits the spline; knots must be finite, at least 2, and strictly increasing in x.
    pub fn new(x: &[f64], y: &[f64], ends: SplineEnds) -> Result<Self, ModelError> {
        let bad = |reason: String| Err(ModelError::InvalidFunction(reason));
        if x.len() != y.len() {
            return bad(format!("spline has {} x values and {} y values", x.len(), y.len()));
        }
        if x.len() < 2 {
            return bad(format!("spline needs at least 2 knots, has {}", x.len()));
        }
        if !x.iter().chain(y).all(|v| v.is_finite()) {
            return bad("spline knots are not finite".into());
        }
        if let Some(i) = (1..x.len()).find(|&i| x[i] <= x[i - 1]) {
            return bad(format!("spline x values not strictly increasing at knot {i} ({} after {})", x[i], x[i - 1]));
        }
        let (b, c, d) = match ends {
            SplineEnds::Fmm => fmm_coefficients(x, y),
            SplineEnds::Natural => natural_coefficients(x, y),
        };
        Ok(Self { x: x.to_vec(), y: y.to_vec(), b, c, d })
    }

    pub fn knots(&self) -> (&[f64], &[f64]) {
        (&self.x, &self.y)
    }

    #[inline]
    pub fn eval(&self, x: f64) -> FunctionValue {
        let n = self.x.len();
        if x <= self.x[0] {
            return FunctionValue { f: self.y[0] + (x - self.x[0]) * self.b[0], df: self.b[0], ddf: 0.0 };
        }
        if x >= self.x[n - 1] {
            return FunctionValue { f: self.y[n - 1] + (x - self.x[n - 1]) * self.b[n - 1], df: self.b[n - 1], ddf: 0.0 };
        }
        // The interval i with x_i ≤ x < x_{i+1}.
        let i = self.x.partition_point(|&xi| xi <= x) - 1;
        let dx = x - self.x[i];
        let (b, c, d) = (self.b[i], self.c[i], self.d[i]);
        FunctionValue {
            f: self.y[i] + dx * (b + dx * (c + dx * d)),
            df: b + dx * (2.0 * c + 3.0 * dx * d),
            ddf: 2.0 * c + 6.0 * dx * d,
        }
    }
}

/// Forsythe, Malcolm & Moler, *Computer Methods for Mathematical Computations* (1977), `SPLINE`:
/// a tridiagonal system for the second-derivative-like unknowns with the third derivative at each
/// end taken from divided differences of the end knots.
fn fmm_coefficients(x: &[f64], y: &[f64]) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let n = x.len();
    let (mut b, mut c, mut d) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    if n == 2 {
        let s = (y[1] - y[0]) / (x[1] - x[0]);
        b[0] = s;
        b[1] = s;
        return (b, c, d);
    }
    d[0] = x[1] - x[0];
    c[1] = (y[1] - y[0]) / d[0];
    for i in 1..n - 1 {
        d[i] = x[i + 1] - x[i];
        b[i] = 2.0 * (d[i - 1] + d[i]);
        c[i + 1] = (y[i + 1] - y[i]) / d[i];
        c[i] = c[i + 1] - c[i];
    }
    b[0] = -d[0];
    b[n - 1] = -d[n - 2];
    c[0] = 0.0;
    c[n - 1] = 0.0;
    if n > 3 {
        c[0] = c[2] / (x[3] - x[1]) - c[1] / (x[2] - x[0]);
        c[n - 1] = c[n - 2] / (x[n - 1] - x[n - 3]) - c[n - 3] / (x[n - 2] - x[n - 4]);
        c[0] = c[0] * d[0] * d[0] / (x[3] - x[0]);
        c[n - 1] = -c[n - 1] * d[n - 2] * d[n - 2] / (x[n - 1] - x[n - 4]);
    }
    for i in 1..n {
        let t = d[i - 1] / b[i - 1];
        b[i] -= t * d[i - 1];
        c[i] -= t * c[i - 1];
    }
    c[n - 1] /= b[n - 1];
    for i in (0..n - 1).rev() {
        c[i] = (c[i] - d[i] * c[i + 1]) / b[i];
    }
    b[n - 1] = (y[n - 1] - y[n - 2]) / d[n - 2] + d[n - 2] * (c[n - 2] + 2.0 * c[n - 1]);
    for i in 0..n - 1 {
        b[i] = (y[i + 1] - y[i]) / d[i] - d[i] * (c[i + 1] + 2.0 * c[i]);
        d[i] = (c[i + 1] - c[i]) / d[i];
        c[i] *= 3.0;
    }
    c[n - 1] *= 3.0;
    d[n - 1] = d[n - 2];
    (b, c, d)
}

/// Natural cubic spline: second derivatives `m_i` from the tridiagonal system with `m_0 = m_n = 0`.
fn natural_coefficients(x: &[f64], y: &[f64]) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let n = x.len();
    let h: Vec<f64> = (0..n - 1).map(|i| x[i + 1] - x[i]).collect();
    let mut m = vec![0.0; n];
    if n > 2 {
        // Thomas algorithm on the interior unknowns m_1..m_{n−2}.
        let k = n - 2;
        let (mut diag, mut rhs) = (vec![0.0; k], vec![0.0; k]);
        for j in 0..k {
            let i = j + 1;
            diag[j] = 2.0 * (h[i - 1] + h[i]);
            rhs[j] = 6.0 * ((y[i + 1] - y[i]) / h[i] - (y[i] - y[i - 1]) / h[i - 1]);
        }
        for j in 1..k {
            let w = h[j] / diag[j - 1];
            diag[j] -= w * h[j];
            rhs[j] -= w * rhs[j - 1];
        }
        m[k] = rhs[k - 1] / diag[k - 1];
        for j in (0..k - 1).rev() {
            m[j + 1] = (rhs[j] - h[j + 1] * m[j + 2]) / diag[j];
        }
    }
    let (mut b, mut c, mut d) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    for i in 0..n - 1 {
        b[i] = (y[i + 1] - y[i]) / h[i] - h[i] * (2.0 * m[i] + m[i + 1]) / 6.0;
        c[i] = m[i] / 2.0;
        d[i] = (m[i + 1] - m[i]) / (6.0 * h[i]);
    }
    // Slope at the last knot, for extrapolation.
    let i = n - 2;
    b[n - 1] = b[i] + h[i] * (2.0 * c[i] + 3.0 * h[i] * d[i]);
    (b, c, d)
}
