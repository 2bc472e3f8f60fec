//! Jerk-limited retiming.

use super::super::{PiecewisePoly, TrajError};
use super::grid::Grid;
use super::topp::SolverLimits;
use super::{RetimeOptions, Retimed};

pub(super) fn retime(
    _curve: &PiecewisePoly,
    _grid: &Grid,
    _limits: &SolverLimits,
    _options: &RetimeOptions,
) -> Result<Retimed, TrajError> {
    Err(TrajError::Unsupported("j_max"))
}
