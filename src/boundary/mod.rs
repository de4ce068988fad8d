//! Boundary models. The domain box's walls act on the fluid as a virtual continuation of the
//! particle lattice beyond each wall plane (`wall.rs`): the density a particle near a wall is
//! missing is restored, and its pressure pushes it away from the wall, so fluid rests on the floor
//! at rest density instead of sinking into it. Along a periodic axis there are no walls: the two
//! faces are joined (`periodic.rs`).

mod periodic;
mod wall;

pub use periodic::PeriodicBox;
pub use wall::{WallTable, WallTerms, WALL_TABLE_SIZE};
