//! Compiles the league's schemas in `proto/` with protox (a pure-Rust protobuf compiler), so a
//! fresh machine needs no `protoc`.

use std::path::PathBuf;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let proto_dir = PathBuf::from("proto");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&proto_dir)?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "proto"))
        .collect();
    files.sort();
    println!("cargo:rerun-if-changed=proto");
    for f in &files {
        println!("cargo:rerun-if-changed={}", f.display());
    }
    let descriptors = protox::compile(&files, [&proto_dir])?;
    let mut config = prost_build::Config::new();
    // Messages that the JSON dump (`log dump`) and tests print.
    config.type_attribute(".", "#[derive(serde::Serialize)]");
    // `google.protobuf.Any` (prost-types) has no serde support; nobody reads these fields.
    for field in [
        ".RobotFeedback.custom",
        ".RobotSpecs.custom",
        ".RealismConfig.custom",
    ] {
        config.field_attribute(field, "#[serde(skip)]");
    }
    config.compile_fds(descriptors)?;
    Ok(())
}
