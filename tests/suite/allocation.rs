//! The step loop allocates nothing: a counting allocator shows that the number of allocations in
//! flying a prepared run does not grow with the number of integration steps (only amortised row
//! storage grows). The allocator serves the whole suite; it counts per thread, so tests running
//! beside this one do not add to its count.

use skyaero::example::manual_single_stage;
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

struct Counting;

thread_local! {
    // Const-initialised and without a destructor: touching it never allocates.
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

fn count() {
    // A thread being torn down has no counter any more; its allocations are not ours.
    let _ = ALLOCATIONS.try_with(|n| n.set(n.get() + 1));
}

fn allocations() -> usize {
    ALLOCATIONS.with(Cell::get)
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count();
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count();
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations_for(general_step_s: f64) -> (usize, usize) {
    allocations_of(manual_single_stage(), general_step_s)
}

fn allocations_of(mut deck: skyaero::Deck, general_step_s: f64) -> (usize, usize) {
    deck.steps.general_s = general_step_s;
    deck.options.print_interval_s = 1.0; // rows do not scale with the step count
                                         // Preparing is done once per deck; flying is what a dispersion study repeats.
    let prepared = deck.prepare().expect("prepares");
    let before = allocations();
    let f = prepared.fly(skyaero::Fidelity::Full).expect("flies");
    let after = allocations();
    (after - before, f.primary().rows.len())
}

#[test]
fn allocations_do_not_grow_with_the_step_count() {
    let (coarse, rows_a) = allocations_for(0.05);
    let (fine, rows_b) = allocations_for(0.005); // ten times as many steps
    assert!(rows_a.abs_diff(rows_b) < 5, "{rows_a} vs {rows_b}");
    assert!(
        fine <= coarse + 5,
        "allocations grew with steps: {coarse} → {fine}"
    );
    assert!(coarse < 400, "{coarse} allocations for one flight");
}

#[test]
fn the_3d_model_allocates_nothing_per_step_either() {
    let mut deck = skyaero::example::manual_with_wind();
    deck.options.model = skyaero::deck::FlightModel::ThreeD;
    let (coarse, rows_a) = allocations_of(deck.clone(), 0.05);
    let (fine, rows_b) = allocations_of(deck, 0.005);
    assert!(rows_a.abs_diff(rows_b) < 5, "{rows_a} vs {rows_b}");
    assert!(
        fine <= coarse + 5,
        "allocations grew with steps: {coarse} → {fine}"
    );
}
