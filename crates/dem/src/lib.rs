//! sandslug's 2D discrete element engine: identical discs with the contact law of Pingle, Fleck,
//! Wadley & Deshpande (2012), Eqs. 1–5 (Hookean normal spring and dashpot, tangential spring with
//! Coulomb friction and history, disc spin), velocity Verlet, a cell-sorted Verlet list, plane
//! walls and a free or fixed target. No I/O: the engine never reads files, the environment or
//! the clock.
//!
//! Units are SI throughout. The column moves in −x2 towards the target at x2 = x_t.

pub mod boundary;
pub mod checkpoint;
pub mod codec;
pub mod contact;
pub mod error;
pub mod integrate;
pub mod math;
pub mod neighbor;
pub mod pairs;
pub mod particles;
mod pending_kick;
pub mod simd;
mod stale;
pub mod step;
mod tail;
mod team;
pub mod world;

pub use boundary::{Lateral, Target, TargetKind};
pub use contact::{ContactModel, ContactSpec};
pub use error::DemError;
pub use math::{Vec2, DIM};
pub use particles::{Disc, Particles};
pub use simd::Kernel;
pub use step::{Counters, Pipeline, StageTimers, Stale};
pub use team::{members as team_members, on_pool, Cuts};
pub use world::{Impulses, Options, Params, StepOutputs, Surface, World, WorldSpec};
