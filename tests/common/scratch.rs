//! The tests' one scratch-folder helper, shared by the integration tests (`tests/common`) and
//! the library's own tests (`src/app/tests` includes this file by path).

use std::path::PathBuf;

/// A scratch folder unique to this test process and `name`.
pub fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("armviz-test-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a scratch folder");
    dir
}
