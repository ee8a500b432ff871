//! Allocation checks of the FMI 3.0 functions with a counting global allocator: the per-step
//! calls (arrays and scalars set and got by FMI 3.0 value references, `time`, fmi3DoStep)
//! allocate nothing, and freeing an instance returns all its memory, the value-reference
//! lookup and its buffers included.
//!
//! Counts are kept per thread, so tests running in parallel do not see each other.

mod fmi3_support;

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use fmi3_support::arrays::{vr, ArrayToy};
use fmi3_support::Session;
use pneumatic_platform::fmi::fmi3::abi;
use pneumatic_platform::fmi::fmi3::types::*;
use pneumatic_platform::fmi::FmuModel;
use pneumatic_platform::fmus::{CueingChainFmu, MotionSystemFmu};

struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
    static LIVE_BYTES: Cell<isize> = const { Cell::new(0) };
}

fn record(allocations: usize, bytes: isize) {
    let _ = ALLOCATIONS.try_with(|count| count.set(count.get() + allocations));
    let _ = LIVE_BYTES.try_with(|live| live.set(live.get() + bytes));
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        record(1, layout.size() as isize);
        unsafe { System.alloc(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        record(0, -(layout.size() as isize));
        unsafe { System.dealloc(ptr, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        record(1, new_size as isize - layout.size() as isize);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

fn allocations() -> usize {
    ALLOCATIONS.with(Cell::get)
}

fn live_bytes() -> isize {
    LIVE_BYTES.with(Cell::get)
}

fn step(instance: Fmi3Instance, t: f64, h: f64) -> (Fmi3Status, f64) {
    let (mut event, mut terminate, mut early, mut last) = (0u8, 0u8, 0u8, 0.0);
    let status = unsafe {
        abi::fmi3DoStep::<ArrayToy>(
            instance,
            t,
            h,
            FMI3_TRUE,
            &mut event,
            &mut terminate,
            &mut early,
            &mut last,
        )
    };
    (status, last)
}

#[test]
fn set_step_get_cycles_allocate_nothing() {
    let s = Session::<ArrayToy>::started(0.0);
    let inputs = [vr::U, vr::GAIN];
    let outputs = [vr::Y, vr::TIME, vr::U];
    let counter = [vr::COUNT];
    let h = 1e-3;
    let mut values = [0.0; 7];
    let mut count = [0i32];
    let before = allocations();
    for i in 0..10_000 {
        let t = i as f64 * h;
        // An array input and a tunable parameter (which makes the FMU copy the model first).
        let x = (i as f64 * 1e-3).sin();
        let set = [x, -x, 2.0 * x, 1.0 + (i % 7) as f64 * 0.1];
        unsafe {
            assert_eq!(
                abi::fmi3SetFloat64::<ArrayToy>(s.instance, inputs.as_ptr(), 2, set.as_ptr(), 4),
                Fmi3Status::Ok
            );
            assert_eq!(step(s.instance, t, h).0, Fmi3Status::Ok);
            assert_eq!(
                abi::fmi3GetFloat64::<ArrayToy>(
                    s.instance,
                    outputs.as_ptr(),
                    3,
                    values.as_mut_ptr(),
                    7
                ),
                Fmi3Status::Ok
            );
            assert_eq!(
                abi::fmi3GetInt32::<ArrayToy>(
                    s.instance,
                    counter.as_ptr(),
                    1,
                    count.as_mut_ptr(),
                    1
                ),
                Fmi3Status::Ok
            );
        }
    }
    let during = allocations() - before;
    assert_eq!(
        during, 0,
        "10,000 set/step/get cycles allocated {during} times"
    );
    assert_eq!(count[0], 10_000);
    // `time`, read with the arrays: the end of the last step as the master computed it.
    assert_eq!(values[3].to_bits(), (9_999.0 * h + h).to_bits());
}

/// 500 steps of 10 ms of a fresh `M` at rest allocate nothing.
fn steps_at_rest_allocate_nothing<M: FmuModel>() {
    let s = Session::<M>::started(0.0);
    let h = 0.01;
    let before = allocations();
    for i in 0..500 {
        let report = s.step(i as f64 * h, h);
        assert_eq!(report.status, Fmi3Status::Ok, "{:?}", s.log.lines());
    }
    assert_eq!(allocations() - before, 0, "{}", M::MODEL_IDENTIFIER);
}

#[test]
fn motion_system_steps_allocate_nothing() {
    steps_at_rest_allocate_nothing::<MotionSystemFmu>();
}

/// The chain's cueing and platform inside one FMU (driven by vehicle cues, with the guard at
/// work: tests/fmi3_allocations.rs).
#[test]
fn cueing_chain_steps_allocate_nothing() {
    steps_at_rest_allocate_nothing::<CueingChainFmu>();
}

/// 20 instances of `M`, each stepped once with an FMU state left to the instance, leave no
/// byte behind.
fn freeing_returns_all_memory<M: FmuModel>() {
    // Once first, so that what the process sets up lazily on first use is not counted.
    drop(Session::<M>::started(0.0));
    let before = live_bytes();
    for _ in 0..20 {
        let s = Session::<M>::started(0.0);
        let _state = s.get_state(); // freed with the instance
        assert_eq!(s.step(0.0, 0.01).status, Fmi3Status::Ok);
        drop(s);
    }
    assert_eq!(
        live_bytes() - before,
        0,
        "{}: bytes left after 20 instances",
        M::MODEL_IDENTIFIER
    );
}

#[test]
fn freeing_an_instance_returns_all_its_memory() {
    freeing_returns_all_memory::<MotionSystemFmu>();
    freeing_returns_all_memory::<CueingChainFmu>();
}
