//! cycletune makes cyclic industrial-robot applications faster without overheating the motors.
//!
//! The method is the two-level optimization of Guilbert, Wieber and Joly (INRIA RR-6074, 2006):
//! a model-based generator of fastest motions under a thermal budget, and a derivative-free
//! optimizer that allocates those budgets from cycles measured on the real cell.
#![warn(missing_docs)]

/// HTTP API: routes, access control by token and role, JSON extractor, problem+json errors,
/// the OpenAPI contract.
pub mod api;
/// Robot cells and cyclic tasks as users describe them, and their validation.
pub mod cell;
/// Command line, environment and log set-up of the `cycletune` binary.
pub mod config;
/// One-command demo of §6.1 (Tables 6–8) on simulated cells: report, CSV and SVG.
pub mod demo;
/// PLC gateway loop: ask a session for the next cycle, run it on a cell, post the measurement.
pub mod gateway;
/// Optimization sessions as jobs: one tokio task per active session, recovery by replay.
pub mod jobs;
/// Sizing: simulated gateways against a server on this machine (`cycletune loadtest`).
pub mod loadtest;
/// Physics: thermal model, robot dynamics, geometric paths.
pub mod model;
/// Optimizers: NEWUOA, penalties and augmented Lagrangian (§5), SQP (§4.2.2).
pub mod optim;
/// Time laws along a path: BANG-zero-BANG, analytic optimum, optimal spline (§4).
pub mod profile;
/// Optimization sessions: the two-level algorithm as a deterministic state machine (§3.3).
pub mod session;
/// Simulated robot cell: runs a cycle request with "true", perturbed dynamics (seeded).
pub mod sim;
/// Storage: the SQLite pool, migrations, one repository per resource.
pub mod store;
