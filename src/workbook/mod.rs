//! Workbook I/O: the label-anchored reader, the template/Input-sheet writer and the output
//! sheets with native charts (architecture.md "Workbook I/O"). One layout description
//! (`templates/layout.toml`) drives both the reader and the template writer.

pub mod atomic;
pub mod charts;
pub mod layout;
pub mod read;
pub mod template;
pub mod write;
