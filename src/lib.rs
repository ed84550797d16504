//! Landscaper: turns a piece of the Earth into a 3D-printable scale model.
//!
//! The binary is a thin CLI over this library:
//! * [`pipeline`] wires the stages (crates under `stages/`) into one DAG;
//! * [`dag`] runs a DAG against the content-addressed cache (`cache/`);
//! * [`build`](mod@build) is what `landscaper build` does: run, then write the outputs;
//! * [`debug`] writes `--debug-geojson` files;
//! * [`reprint`](mod@reprint) packs some pieces of a finished build anew, from the cache;
//! * [`report`] writes `report.json` and the terminal table;
//! * [`progress`] draws progress bars;
//! * [`slice`](mod@slice) compares a build's estimates with PrusaSlicer's.
pub mod build;
pub mod coupon;
pub mod dag;
pub mod debug;
pub mod demo;
pub mod interrupt;
pub mod pipeline;
pub mod plan;
pub mod progress;
pub mod report;
pub mod reprint;
pub mod slice;

pub use build::{build, BuildOptions, Error};
