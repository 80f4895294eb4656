//! The seam between whoever offers algorithms by name (the CLI's built-ins, a user's binary) and
//! whoever runs them (`shoal run`, `shoal compare`, a sweep): a name and a scenario in, the
//! pilots and the parameters they run with out. The simulator itself never looks a name up.

use shoal_behavior::Pilot;

use crate::scenario::Scenario;

/// One algorithm made ready for one scenario.
pub struct Built {
    /// One pilot per vehicle, leader first.
    pub pilots: Vec<Box<dyn Pilot>>,
    /// The parameters the pilots run with, defaults included (recorded in metrics.json and
    /// in sweep records so that a run can be made again).
    pub parameters: serde_json::Value,
}

/// A set of algorithms known by name.
pub trait Algorithms: Sync {
    /// Every name, with a line saying what it is.
    fn list(&self) -> Vec<(String, String)>;

    /// `name`'s pilots for `scenario`, or why it cannot be run there (an unknown name, a
    /// single-vehicle algorithm on a group, a bad parameter in the scenario's `baselines`).
    fn build(&self, name: &str, scenario: &Scenario) -> Result<Built, String>;

    /// Checks the scenario's parameters for `name` without building anything for a run (what
    /// `shoal validate` calls for every algorithm named in `baselines`). By default: build it.
    fn check(&self, name: &str, scenario: &Scenario) -> Result<(), String> {
        self.build(name, scenario).map(|_| ())
    }
}
