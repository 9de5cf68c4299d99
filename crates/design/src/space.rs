//! The design space: a finite grid, the Cartesian product of one list of values per parameter
//! (numbers from a `{ from, to, step }` range or a list, integers and categorical values such as
//! an inverted end link as lists). Designs are numbered in mixed radix, the last parameter
//! varying fastest, like a sweep's `[grid]`. Distances are in grid steps, which is what the
//! surrogate smooths over and what "within one grid step of the optimum" means.

use toml::Value;

/// One parameter of the space.
#[derive(Debug, Clone, PartialEq)]
pub struct Param {
    /// The dotted scene path a sweep point sets (`linkbot.0.theta_c`).
    pub path: String,
    /// Its values in grid order (ascending for numbers).
    pub values: Vec<Value>,
    /// Whether every value is a number: numeric parameters are ordered, so a grid step along
    /// them is a neighbour; categorical ones are not.
    pub numeric: bool,
}

impl Param {
    /// Value `i` as a number (NaN for a categorical value).
    pub fn number(&self, i: usize) -> f64 {
        match &self.values[i] {
            Value::Integer(v) => *v as f64,
            Value::Float(v) => *v,
            _ => f64::NAN,
        }
    }

    /// The short name (the last path component).
    pub fn short(&self) -> &str {
        self.path.rsplit('.').next().unwrap_or(&self.path)
    }
}

/// The grid of designs.
#[derive(Debug, Clone, PartialEq)]
pub struct Space {
    /// Parameters in sorted path order (as TOML tables keep them, like a sweep's `[grid]`).
    pub params: Vec<Param>,
}

/// Squared distance a categorical mismatch counts as (two grid steps).
const CATEGORICAL_D2: f64 = 4.0;

impl Space {
    /// Number of designs.
    pub fn len(&self) -> usize {
        self.params.iter().map(|p| p.values.len()).product()
    }

    /// Whether the space is empty (it never is once parsed).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Grid coordinates of design `i`.
    pub fn coords(&self, mut i: usize) -> Vec<usize> {
        let mut c = vec![0; self.params.len()];
        for (k, p) in self.params.iter().enumerate().rev() {
            c[k] = i % p.values.len();
            i /= p.values.len();
        }
        c
    }

    /// Design number of grid coordinates.
    pub fn index(&self, c: &[usize]) -> usize {
        self.params
            .iter()
            .zip(c)
            .fold(0, |acc, (p, &x)| acc * p.values.len() + x)
    }

    /// `(path, value)` of every parameter of design `i`.
    pub fn values(&self, i: usize) -> Vec<(String, Value)> {
        self.params
            .iter()
            .zip(self.coords(i))
            .map(|(p, c)| (p.path.clone(), p.values[c].clone()))
            .collect()
    }

    /// `theta_c = 90, alpha_s = 75, n = 15`.
    pub fn label(&self, i: usize) -> String {
        self.params
            .iter()
            .zip(self.coords(i))
            .map(|(p, c)| format!("{} = {}", p.short(), p.values[c]))
            .collect::<Vec<_>>()
            .join(", ")
    }

    /// Squared distance in grid steps (a categorical mismatch counts as two steps). No
    /// allocation: the surrogate calls it for every pair of designs each round.
    pub fn distance2(&self, mut a: usize, mut b: usize) -> f64 {
        let mut d2 = 0.0;
        for p in self.params.iter().rev() {
            let n = p.values.len();
            let (x, y) = (a % n, b % n);
            (a, b) = (a / n, b / n);
            d2 += if p.numeric {
                (x as f64 - y as f64).powi(2)
            } else if x == y {
                0.0
            } else {
                CATEGORICAL_D2
            };
        }
        d2
    }

    /// Largest per-parameter distance in grid steps (a categorical mismatch is a step): "within
    /// one grid step" means at most 1 here.
    pub fn steps(&self, a: usize, b: usize) -> usize {
        self.coords(a)
            .iter()
            .zip(self.coords(b))
            .zip(&self.params)
            .map(|((x, y), p)| {
                if p.numeric {
                    x.abs_diff(y)
                } else {
                    usize::from(*x != y)
                }
            })
            .max()
            .unwrap_or(0)
    }

    /// The first round's designs: every `stride`-th value of each numeric parameter (and its
    /// last value, so the edges are seen), every value of each categorical one.
    pub fn coarse(&self, stride: usize) -> Vec<usize> {
        let stride = stride.max(1);
        (0..self.len())
            .filter(|&i| {
                self.coords(i)
                    .iter()
                    .zip(&self.params)
                    .all(|(&c, p)| !p.numeric || c % stride == 0 || c + 1 == p.values.len())
            })
            .collect()
    }

    /// The design whose values equal `want` (every parameter given), if it is on the grid.
    pub fn find(&self, want: &[(String, Value)]) -> Option<usize> {
        let mut c = Vec::with_capacity(self.params.len());
        for p in &self.params {
            let (_, v) = want.iter().find(|(k, _)| *k == p.path)?;
            c.push(p.values.iter().position(|x| same(x, v))?);
        }
        Some(self.index(&c))
    }
}

/// Equal values, integers and floats compared as numbers.
pub fn same(a: &Value, b: &Value) -> bool {
    let num = |v: &Value| match v {
        Value::Integer(x) => Some(*x as f64),
        Value::Float(x) => Some(*x),
        _ => None,
    };
    match (num(a), num(b)) {
        (Some(x), Some(y)) => (x - y).abs() <= 1e-9 * x.abs().max(1.0),
        _ => a == b,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn space() -> Space {
        let nums = |v: &[i64]| v.iter().map(|&x| Value::Integer(x)).collect::<Vec<_>>();
        Space {
            params: vec![
                Param {
                    path: "linkbot.0.theta_c".into(),
                    values: nums(&[10, 20, 30, 40, 50]),
                    numeric: true,
                },
                Param {
                    path: "linkbot.0.inverted".into(),
                    values: vec![Value::Array(vec![]), Value::Array(vec!["left_end".into()])],
                    numeric: false,
                },
            ],
        }
    }

    #[test]
    fn mixed_radix_round_trips_and_distances_count_steps() {
        let s = space();
        assert_eq!(s.len(), 10);
        for i in 0..s.len() {
            assert_eq!(s.index(&s.coords(i)), i);
        }
        assert_eq!(s.coords(3), [1, 1]);
        assert_eq!(s.label(3), "theta_c = 20, inverted = [\"left_end\"]");
        assert_eq!(s.distance2(0, 4), 4.0);
        assert_eq!(s.distance2(0, 1), 4.0);
        assert_eq!(s.steps(0, 3), 1);
        // Every other theta_c plus the last, both inversions.
        assert_eq!(s.coarse(2), [0, 1, 4, 5, 8, 9]);
        let want = vec![
            ("linkbot.0.theta_c".to_string(), Value::Float(30.0)),
            ("linkbot.0.inverted".to_string(), Value::Array(vec![])),
        ];
        assert_eq!(s.find(&want), Some(4));
    }
}
