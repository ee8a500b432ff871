//! Allocation checks of the FMI runtime with a counting global allocator: the per-step calls
//! allocate nothing, and freeing an instance returns all its memory, whatever its state.
//!
//! Counts are kept per thread, so tests running in parallel do not see each other.

#![cfg(not(all(target_vendor = "apple", target_arch = "aarch64")))]

mod fmi2_support;

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use fmi2_support::toy::{vr, Toy};
use fmi2_support::Session;
use pneumatic_platform::fmi::fmi2::abi;
use pneumatic_platform::fmi::fmi2::types::*;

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

#[test]
fn set_step_get_cycles_allocate_nothing() {
    let s = Session::<Toy>::started(0.0);
    let inputs = [vr::U, vr::RATE];
    let outputs = [vr::X, vr::U, vr::RATE];
    let (counter, enabled) = (vr::STEPS, vr::ENABLED);
    let h = 1e-3;
    let mut values = [0.0; 3];
    let (mut steps, mut on) = (0, 0);
    let before = allocations();
    for i in 0..10_000 {
        let t = i as f64 * h;
        // An input and a tunable parameter (which makes the FMU copy the model first).
        let set = [(i as f64 * 1e-3).sin(), 0.5 + (i % 7) as f64 * 0.1];
        unsafe {
            assert_eq!(
                abi::fmi2_set_real::<Toy>(s.c, inputs.as_ptr(), 2, set.as_ptr()),
                Fmi2Status::Ok
            );
            assert_eq!(
                abi::fmi2_do_step::<Toy>(s.c, t, h, FMI2_TRUE),
                Fmi2Status::Ok
            );
            assert_eq!(
                abi::fmi2_get_real::<Toy>(s.c, outputs.as_ptr(), 3, values.as_mut_ptr()),
                Fmi2Status::Ok
            );
            assert_eq!(
                abi::fmi2_get_integer::<Toy>(s.c, &counter, 1, &mut steps),
                Fmi2Status::Ok
            );
            assert_eq!(
                abi::fmi2_get_boolean::<Toy>(s.c, &enabled, 1, &mut on),
                Fmi2Status::Ok
            );
        }
        assert_eq!(values[1], set[0]);
    }
    let after = allocations();
    assert_eq!(steps, 10_000);
    assert_eq!(after - before, 0, "the hot path allocated");
    assert!(s.log.lines().is_empty());
}

/// Drives a fresh instance to a state, leaves FMU states unfreed, frees the instance.
fn live_bytes_left_by(drive: impl Fn(&Session<Toy>)) -> isize {
    let before = live_bytes();
    let s = Session::<Toy>::new();
    let _state = s.get_state();
    let _another = s.get_state();
    drive(&s);
    s.free();
    live_bytes() - before
}

#[test]
fn freeing_an_instance_returns_all_its_memory() {
    let run = |s: &Session<Toy>| {
        assert_eq!(s.setup(0.0, None), Fmi2Status::Ok);
        assert_eq!(s.enter_init(), Fmi2Status::Ok);
        assert_eq!(s.exit_init(), Fmi2Status::Ok);
        for i in 0..10 {
            assert_eq!(s.step(i as f64 * 0.01, 0.01), Fmi2Status::Ok);
        }
        let bytes = s.serialize(s.get_state());
        let restored = s.deserialize(&bytes).expect("deserialize");
        assert_eq!(s.set_state(restored), Fmi2Status::Ok);
    };
    assert_eq!(live_bytes_left_by(|_| {}), 0, "Instantiated");
    assert_eq!(live_bytes_left_by(run), 0, "StepComplete");
    assert_eq!(
        live_bytes_left_by(|s| {
            assert_eq!(s.set_real(vr::K, 0.0), Fmi2Status::Ok);
            assert_eq!(s.setup(0.0, None), Fmi2Status::Ok);
            assert_eq!(s.enter_init(), Fmi2Status::Ok);
            assert_eq!(s.exit_init(), Fmi2Status::Error);
            s.log.clear();
        }),
        0,
        "Error"
    );
    let fatal = |s: &Session<Toy>| {
        assert_eq!(s.set_integer(vr::PANIC_AT_STEP, 0), Fmi2Status::Ok);
        assert_eq!(s.setup(0.0, None), Fmi2Status::Ok);
        assert_eq!(s.enter_init(), Fmi2Status::Ok);
        assert_eq!(s.exit_init(), Fmi2Status::Ok);
        assert_eq!(s.step(0.0, 0.01), Fmi2Status::Fatal);
        s.log.clear();
    };
    // The test harness captures what the default panic hook prints, in a buffer that grows:
    // print panics straight to stderr instead. The first panic of a process sets up the panic
    // machinery once; measure the second.
    std::panic::set_hook(Box::new(|info| {
        use std::io::Write;
        let _ = writeln!(std::io::stderr(), "{info}");
    }));
    live_bytes_left_by(fatal);
    assert_eq!(live_bytes_left_by(fatal), 0, "Fatal");
}
