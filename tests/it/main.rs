//! The one integration-test binary: a module per topic.

mod actuation;
mod agreement;
mod animate;
mod bad_input;
mod ci;
mod edges;
mod export;
mod fuzz;
mod golden;
mod help;
mod hostile;
mod parquet;
mod plot;
mod properties;
mod reference;
mod reference_actuation;
mod reference_roll;
mod render;
mod report;
mod roll;
mod scene;
mod sensitivity;
mod support;
mod tolerance;
mod tune;
