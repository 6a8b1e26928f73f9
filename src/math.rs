//! Small helpers with the exact conventions of their WGSL twins in
//! `shaders/shared/math.wgsl`: the styling formulas need them defined where
//! WGSL's built-ins are not.

/// `base^exponent` for `base` in [0, 1] and `exponent >= 0`, with the
/// conventions the formulas need and both CPU and WGSL agree on:
/// `x^0 = 1` (also `0^0`) and `0^e = 0` for `e > 0`. (WGSL's `pow` is
/// undefined at 0, so both sides spell the cases out.)
#[inline]
pub fn pow_safe(base: f32, exponent: f32) -> f32 {
    if exponent == 0.0 {
        1.0
    } else if base <= 0.0 {
        0.0
    } else {
        base.powf(exponent)
    }
}

/// `x - floor(x)`, as WGSL's `fract`.
#[inline]
pub fn fract(x: f32) -> f32 {
    x - x.floor()
}
