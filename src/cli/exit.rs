//! Exit statuses (issue 9): 2 for input that cannot be used or an output that was refused, 1 for
//! a run that fails physically (never leaves the launcher, no impact within the time bound,
//! diverges), 0 for success — with warnings printed for questionable-but-usable input.

use skyaero::RunError;

/// Input unusable or output refused.
pub const UNUSABLE: u8 = 2;
/// The deck was usable but the flight failed.
pub const PHYSICAL: u8 = 1;

/// The exit status for an error that reached the command line.
pub fn code(e: &anyhow::Error) -> u8 {
    let physical = e.chain().any(|c| {
        c.downcast_ref::<RunError>()
            .is_some_and(|r| !matches!(r, RunError::Deck(_)))
    });
    if physical {
        PHYSICAL
    } else {
        UNUSABLE
    }
}
