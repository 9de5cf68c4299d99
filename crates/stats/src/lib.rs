//! linkbots-stats: the hypothesis tests behind the CI baseline check and the paper's claims.
//!
//! One crate, so both use the same tails and the same corrections:
//! - [`normal`]: the normal distribution's tails and quantiles (`erfc`, Chebyshev fit).
//! - [`binomial`]: exact binomial tails, Clopper-Pearson and Wilson intervals. Why exact: the
//!   probabilities that matter (a gait that almost never happens, a passage that almost always
//!   does) sit near 0 or 1, where normal approximations are anti-conservative.
//! - [`two_sample`]: z tests of two means or two proportions and Fisher's exact test.
//! - [`trend`]: the Jonckheere-Terpstra test of a monotone trend over ordered groups, and the
//!   slope of a weighted least-squares line through estimates with standard errors.
//! - [`family`]: Holm's step-down correction, which keeps the probability of one or more false
//!   rejections in a family at most alpha under any dependence between the tests.
//!
//! Every function is pure and panics on nothing: invalid input gives NaN, and a NaN p-value
//! counts as 1 (no evidence) wherever p-values are combined.

pub mod binomial;
pub mod family;
pub mod normal;
pub mod trend;
pub mod two_sample;

pub use binomial::{binomial_at_least, binomial_at_most, clopper_pearson, wilson};
pub use family::holm;
pub use normal::{erfc, normal_p, normal_quantile, upper_tail};
pub use trend::{Jonckheere, jonckheere, weighted_slope};
pub use two_sample::{fisher_exact, z_means, z_proportions};
