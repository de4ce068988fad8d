//! f64 CPU reference of the SPH equations (filled in by the reference work).
