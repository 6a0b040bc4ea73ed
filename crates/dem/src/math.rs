//! The one place that knows the spatial dimension.
//!
//! The engine is two-dimensional: positions are (x1, x2) with x2 along the column, spins are
//! scalars about the out-of-plane axis. A 3D engine would replace this module (a `Vec3`,
//! spin vectors and `DIM = 3`) and the few kernels that use [`Vec2::perp`].

use std::ops::{Add, AddAssign, Mul, Neg, Sub, SubAssign};

/// Number of spatial dimensions of the engine.
pub const DIM: usize = 2;

/// A 2D vector (x1, x2); in metres, m/s or N depending on use.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Vec2 {
    /// Component along x1 (across the column).
    pub x: f64,
    /// Component along x2 (along the column, pointing away from the target).
    pub y: f64,
}

impl Vec2 {
    /// The zero vector.
    pub const ZERO: Vec2 = Vec2 { x: 0.0, y: 0.0 };

    /// A vector from its components.
    #[inline(always)]
    pub const fn new(x: f64, y: f64) -> Self {
        Vec2 { x, y }
    }

    /// Dot product.
    #[inline(always)]
    pub fn dot(self, o: Vec2) -> f64 {
        self.x * o.x + self.y * o.y
    }

    /// Squared length.
    #[inline(always)]
    pub fn norm2(self) -> f64 {
        self.dot(self)
    }

    /// Length.
    #[inline(always)]
    pub fn norm(self) -> f64 {
        self.norm2().sqrt()
    }

    /// The vector turned by +90° (ẑ × self): the tangent that goes with a normal.
    ///
    /// Negating `self` negates the result exactly, which keeps pair forces exactly antisymmetric.
    #[inline(always)]
    pub fn perp(self) -> Vec2 {
        Vec2::new(-self.y, self.x)
    }

    /// z component of the 2D cross product self × o.
    #[inline(always)]
    pub fn cross(self, o: Vec2) -> f64 {
        self.x * o.y - self.y * o.x
    }
}

impl Add for Vec2 {
    type Output = Vec2;
    #[inline(always)]
    fn add(self, o: Vec2) -> Vec2 {
        Vec2::new(self.x + o.x, self.y + o.y)
    }
}
impl Sub for Vec2 {
    type Output = Vec2;
    #[inline(always)]
    fn sub(self, o: Vec2) -> Vec2 {
        Vec2::new(self.x - o.x, self.y - o.y)
    }
}
impl Neg for Vec2 {
    type Output = Vec2;
    #[inline(always)]
    fn neg(self) -> Vec2 {
        Vec2::new(-self.x, -self.y)
    }
}
impl Mul<f64> for Vec2 {
    type Output = Vec2;
    #[inline(always)]
    fn mul(self, s: f64) -> Vec2 {
        Vec2::new(self.x * s, self.y * s)
    }
}
impl AddAssign for Vec2 {
    #[inline(always)]
    fn add_assign(&mut self, o: Vec2) {
        self.x += o.x;
        self.y += o.y;
    }
}
impl SubAssign for Vec2 {
    #[inline(always)]
    fn sub_assign(&mut self, o: Vec2) {
        self.x -= o.x;
        self.y -= o.y;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn perp_is_exactly_antisymmetric() {
        let n = Vec2::new(0.3, -0.7);
        assert_eq!((-n).perp(), -(n.perp()));
        assert_eq!(n.cross(n.perp()), n.norm2());
    }
}
