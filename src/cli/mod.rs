//! Command-line handlers: plain functions of parsed arguments (clap derive structs), so that
//! `main.rs` only dispatches. Bad input is an error with a message, never a panic.

pub mod heatmap;
pub mod model;

/// A comma-separated list of finite numbers ("X,Y" or "X,Y,VX,VY").
///
/// A newtype, not `Vec<f32>`: clap would read a `Vec` field as "many values" and panic on the
/// type mismatch with this parser.
#[derive(Clone, Debug, PartialEq)]
pub struct Floats(pub Vec<f32>);

/// Parses "X,Y" or "X,Y,VX,VY" (finite numbers, metres and m/s) for clap.
pub fn parse_floats(s: &str) -> Result<Floats, String> {
    s.split(',')
        .map(|t| {
            let v: f32 = t
                .trim()
                .parse()
                .map_err(|_| format!("{t:?} in {s:?} is not a number"))?;
            if v.is_finite() {
                Ok(v)
            } else {
                Err(format!("{t:?} in {s:?} is not finite"))
            }
        })
        .collect::<Result<_, _>>()
        .map(Floats)
}

/// A finite, non-negative number for clap.
pub fn parse_non_negative(s: &str) -> Result<f32, String> {
    match s.trim().parse::<f32>() {
        Ok(v) if v.is_finite() && v >= 0.0 => Ok(v),
        _ => Err(format!("{s:?} is not a finite number >= 0")),
    }
}

/// A time step for clap: 0.1 ms to 1 s, so that a path has a sane number of samples.
pub fn parse_dt(s: &str) -> Result<f32, String> {
    match s.trim().parse::<f32>() {
        Ok(v) if (1e-4..=1.0).contains(&v) => Ok(v),
        _ => Err(format!("{s:?} is not a time step in [0.0001, 1] s")),
    }
}
