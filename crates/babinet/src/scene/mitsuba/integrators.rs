//! Integrator plugins: Mitsuba's `path` (`src/integrators/path.cpp`).

use super::properties::Props;
use crate::error::Result;
use crate::scene::IntegratorDesc;

/// `max_depth` (−1 = unbounded, default), `rr_depth` (default 5, ≥ 1), `hide_emitters`.
pub(crate) fn path<'a>(p: &mut Props<'a>) -> Result<IntegratorDesc> {
    let d = IntegratorDesc::default();
    let max_depth =
        p.integer_in("max_depth", i64::from(d.max_depth), -1, i64::from(i32::MAX))? as i32;
    let rr_depth = p.integer_in("rr_depth", i64::from(d.rr_depth), 1, i64::from(u32::MAX))? as u32;
    let hide_emitters = p.boolean_or("hide_emitters", d.hide_emitters)?;
    Ok(IntegratorDesc {
        max_depth,
        rr_depth,
        hide_emitters,
    })
}
