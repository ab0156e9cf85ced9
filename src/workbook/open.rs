//! The one guarded way into a workbook file: calamine opens .xlsx, .xlsm, .xls and .ods, and a
//! panic inside it on a corrupted file becomes an error naming the file (no input makes skyaero
//! panic). The reader, `convert --from` and `compare` all open workbooks here.

use super::guard::catch;
use super::limits::{check_workbook, LimitError};
use calamine::{open_workbook_auto, Sheets};
use std::fs::File;
use std::io::BufReader;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// An open workbook file.
pub type WorkbookFile = Sheets<BufReader<File>>;

/// Why a workbook file could not be opened or a sheet of it loaded. The calamine error is kept
/// as the source.
#[derive(Debug, Clone, thiserror::Error)]
#[non_exhaustive]
pub enum OpenError {
    /// The file could not be opened, or is not a workbook calamine knows.
    #[error("cannot open {} as a workbook", path.display())]
    Open {
        /// The file.
        path: PathBuf,
        /// calamine's error.
        #[source]
        source: Arc<calamine::Error>,
    },
    /// A sheet could not be loaded.
    #[error("{}: cannot read sheet '{sheet}'", path.display())]
    Sheet {
        /// The file.
        path: PathBuf,
        /// The sheet.
        sheet: String,
        /// calamine's error.
        #[source]
        source: Arc<calamine::Error>,
    },
    /// The file is over the size or cell-count limits, refused before calamine
    /// allocates for it.
    #[error("cannot open {} as a workbook", path.display())]
    TooLarge {
        /// The file.
        path: PathBuf,
        /// Which limit.
        #[source]
        source: LimitError,
    },
    /// calamine panicked on the file.
    #[error("{}: the workbook reader failed on this file (corrupted?)", path.display())]
    Crashed {
        /// The file.
        path: PathBuf,
    },
}

impl OpenError {
    /// A sheet of `path` failed to load.
    pub fn sheet(path: &Path, sheet: &str, source: impl Into<calamine::Error>) -> OpenError {
        OpenError::Sheet {
            path: path.to_path_buf(),
            sheet: sheet.to_string(),
            source: Arc::new(source.into()),
        }
    }
}

/// Open a workbook file once it is within the limits ([`check_workbook`]; `dense` for callers
/// that load its sheets as whole calamine ranges).
pub fn open_workbook(path: &Path, dense: bool) -> Result<WorkbookFile, OpenError> {
    check_workbook(path, dense).map_err(|source| OpenError::TooLarge {
        path: path.to_path_buf(),
        source,
    })?;
    open_workbook_auto(path).map_err(|source| OpenError::Open {
        path: path.to_path_buf(),
        source: Arc::new(source),
    })
}

/// Run `read` (which opens and reads `path`) so that a panic inside calamine becomes
/// [`OpenError::Crashed`]; [`catch`] keeps the panic hook quiet for it.
pub fn guarded<T, E: From<OpenError>>(
    path: &Path,
    read: impl FnOnce() -> Result<T, E>,
) -> Result<T, E> {
    catch(read).unwrap_or_else(|| {
        Err(E::from(OpenError::Crashed {
            path: path.to_path_buf(),
        }))
    })
}

/// The sheet whose name equals `wanted` but for case, spacing and punctuation.
pub fn find_sheet<'n>(names: &'n [String], wanted: &str) -> Option<&'n String> {
    let wanted = crate::label::squash(wanted);
    names.iter().find(|n| crate::label::squash(n) == wanted)
}
