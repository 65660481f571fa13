//! Welding of coincident vertices by position (within a tolerance), so that edges shared by
//! triangles of different meshes, or by duplicated vertices of one mesh, are recognised as
//! interior (FSD Alg. 1 line 10). A uniform hash grid of cell size = tolerance; a query looks at
//! the 27 neighbouring cells, so any two points closer than the tolerance are merged.

use glam::DVec3;
use std::collections::HashMap;

#[derive(Debug, Default)]
pub struct Welder {
    tolerance: f64,
    cells: HashMap<[i64; 3], Vec<u32>>,
    points: Vec<DVec3>,
}

impl Welder {
    pub fn new(tolerance: f64) -> Self {
        assert!(tolerance > 0.0 && tolerance.is_finite());
        Welder {
            tolerance,
            cells: HashMap::new(),
            points: Vec::new(),
        }
    }

    fn cell(&self, p: DVec3) -> [i64; 3] {
        let c = (p / self.tolerance).floor();
        [c.x as i64, c.y as i64, c.z as i64]
    }

    /// The id of the first inserted point within the tolerance of `p`, inserting `p` if none.
    pub fn id(&mut self, p: DVec3) -> u32 {
        let c = self.cell(p);
        let t2 = self.tolerance * self.tolerance;
        for dx in -1..=1 {
            for dy in -1..=1 {
                for dz in -1..=1 {
                    if let Some(ids) = self.cells.get(&[c[0] + dx, c[1] + dy, c[2] + dz]) {
                        if let Some(&i) = ids
                            .iter()
                            .find(|&&i| self.points[i as usize].distance_squared(p) <= t2)
                        {
                            return i;
                        }
                    }
                }
            }
        }
        let id = self.points.len() as u32;
        self.points.push(p);
        self.cells.entry(c).or_default().push(id);
        id
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn merges_within_tolerance_across_cell_borders() {
        let mut w = Welder::new(1e-3);
        let a = w.id(DVec3::new(0.9999e-3, 0.0, 0.0));
        let b = w.id(DVec3::new(1.0001e-3, 0.0, 0.0)); // other cell, 2e-7 away
        let c = w.id(DVec3::new(5e-3, 0.0, 0.0));
        assert_eq!(a, b);
        assert_ne!(a, c);
        assert_eq!(w.id(DVec3::new(5e-3, 0.0, 0.5e-3)), c);
    }
}
