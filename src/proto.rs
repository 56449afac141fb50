//! The league's wire messages, generated from `proto/` by `build.rs`.
//!
//! All schemas declare no package, so prost puts every message in one module (`_.rs`). The
//! names follow prost's conventions: `SSL_WrapperPacket` becomes [`SslWrapperPacket`],
//! `grSim_Packet` becomes [`GrSimPacket`], nested types live in snake_case modules
//! (`referee::Command`).
#![allow(clippy::all, missing_docs, non_camel_case_types)]

include!(concat!(env!("OUT_DIR"), "/_.rs"));
