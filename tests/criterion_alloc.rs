//! The MPFR evaluation loop allocates nothing once its workspace exists
//! (GUIDE §4: rug allocates limbs per value, so values must be reused).
//! A counting global allocator observes the loop.

use dtcheck::criterion::{Arith, Interval, Mpfr, Params, Precision, Sampler, Workspace};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

struct Counting;

thread_local! {
    // Per thread: the test harness's own threads allocate while a test
    // runs, and only the loop's thread is observed.
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

fn count() {
    // `try_with`: a thread being torn down has no counter left, and its
    // allocations are not the loop's.
    let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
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

fn allocations_in_loop<T: Arith>(precision: T::Precision, points: &[Params]) -> usize {
    let mut ws = Workspace::<T>::new(precision);
    let mut out = T::zero(precision);
    // A first pass lets MPFR set up its one-time caches (a few allocations
    // on first use of some code paths); the steady state is what counts.
    for p in points {
        ws.dt_into(p, &mut out);
    }
    let before = allocations();
    for p in points {
        ws.dt_into(p, &mut out);
    }
    allocations() - before
}

#[test]
fn the_counter_sees_this_threads_allocations() {
    let before = allocations();
    let v = std::hint::black_box(vec![1u8; 64]);
    assert!(allocations() > before);
    drop(v);
}

#[test]
fn mpfr_and_interval_loops_do_not_allocate() {
    let points: Vec<Params> = Sampler::new(3).take(300).collect();
    for bits in [2, 53, 64, 128, 1024, 4096, 100_000] {
        let p = Precision::new(bits).unwrap();
        assert_eq!(allocations_in_loop::<Mpfr>(p, &points), 0, "mpfr:{bits}");
        assert_eq!(
            allocations_in_loop::<Interval>(p, &points),
            0,
            "interval:{bits}"
        );
    }
}
