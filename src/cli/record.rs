//! The recording of `gazegrammar demo`: its MCAP file with the grammar, catalogue and
//! configuration that made it.

use std::cell::RefCell;
use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::Path;
use std::rc::Rc;

use gazegrammar::machine::Verified;
use gazegrammar::record::writer::create_file;
use gazegrammar::record::{McapRecorder, Provenance};
use gazegrammar::session::Setup;

/// The demo's recorder, shared so it can be finished after the run.
pub type Shared = Rc<RefCell<McapRecorder<BufWriter<File>>>>;

/// Opens the recording of a simulated session at `path`, storing the grammar, objects and
/// actions files (`[grammar, objects, actions]`), the `settings` and the session's `setup`.
pub fn create(
    path: &Path,
    [grammar, objects, actions]: [&Path; 3],
    settings: &[(&str, String)],
    verified: &Verified,
    setup: &Setup,
) -> Result<Shared, String> {
    let machine = verified.machine();
    let mut metadata = BTreeMap::from([
        ("kind".to_string(), "sim".to_string()),
        ("grammar".to_string(), machine.name.clone()),
    ]);
    metadata.extend(settings.iter().map(|(k, v)| (k.to_string(), v.clone())));
    let provenance =
        Provenance::read(grammar, objects, actions, metadata).map_err(|e| e.to_string())?;
    let recorder = create_file(
        path,
        machine,
        &verified.catalog().objects,
        setup,
        &provenance,
    )
    .map_err(|e| e.to_string())?;
    Ok(Rc::new(RefCell::new(recorder)))
}
