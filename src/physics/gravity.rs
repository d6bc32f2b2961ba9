//! Gravity (buoyancy left out: it is of order ρ/ρ_p ≈ 3·10⁻⁴ for solids in a gas).

use crate::state::Vec2;

/// Weight `F = m g` (N), for mass `m` (kg) and gravitational acceleration `g` (m/s²).
#[inline]
pub fn gravity_force(m: f64, g: &Vec2) -> Vec2 {
    m * g
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weight_points_along_g() {
        let f = gravity_force(2.0, &Vec2::new(0.0, -9.81));
        assert_eq!(f, Vec2::new(0.0, -19.62));
    }
}
