//! FMU states: get/set, serialization round trips, damaged and foreign states.
//!
//! Expected results are written down from the FMI 2.0 standard and from the toy's own
//! equation, not read back from the runtime.

#![cfg(not(all(target_vendor = "apple", target_arch = "aarch64")))]

mod fmi2_support;

use fmi2_support::toy::{vr, Other, Toy, ToyV2};
use fmi2_support::*;
use pneumatic_platform::fmi::fmi2::abi;
use pneumatic_platform::fmi::fmi2::types::*;

// ----- FMU states --------------------------------------------------------------------------

/// Steps `n` times from `t0` with u = cos(i), returns the bits of x and the steps counter.
fn continue_run(s: &Session<Toy>, t0: f64, n: usize) -> Vec<u64> {
    (0..n)
        .flat_map(|i| {
            let t = t0 + i as f64 * H;
            assert_eq!(s.set_real(vr::U, (i as f64).cos()), Fmi2Status::Ok);
            assert_eq!(s.step(t, H), Fmi2Status::Ok, "{:?}", s.log.lines());
            [
                s.get_real(vr::X).expect("x").to_bits(),
                s.get_integer(vr::STEPS).expect("n") as u64,
            ]
        })
        .collect()
}

#[test]
fn fmu_states_reproduce_the_continued_run_bit_for_bit() {
    let s = Session::<Toy>::started(0.0);
    assert_eq!(s.set_real(vr::RATE, 0.125), Fmi2Status::Ok);
    continue_run(&s, 0.0, 20);
    let t1 = 20.0 * H;
    let state = s.get_state();
    let reference = continue_run(&s, t1, 30);

    // Set back into the same instance.
    assert_eq!(s.set_state(state), Fmi2Status::Ok);
    assert_eq!(continue_run(&s, t1, 30), reference);

    // Serialized, then deserialized into a fresh instance (still Instantiated).
    let bytes = s.serialize(state);
    let fresh = Session::<Toy>::new();
    let restored = fresh.deserialize(&bytes).expect("deserialize");
    assert_eq!(fresh.set_state(restored), Fmi2Status::Ok);
    assert_eq!(fresh.state_name(), "StepComplete");
    assert_eq!(fresh.last_successful_time(), Ok(t1));
    assert_eq!(fresh.get_real(vr::RATE), Ok(0.125));
    assert_eq!(continue_run(&fresh, t1, 30), reference);

    // Serializing the restored state gives the same bytes.
    assert_eq!(fresh.serialize(restored), bytes);
}

#[test]
fn a_state_can_be_overwritten_and_freed() {
    let s = Session::<Toy>::started(0.0);
    let mut state = s.get_state();
    continue_run(&s, 0.0, 5);
    // fmi2GetFMUstate with *state != NULL overwrites it in place.
    let handle = state;
    assert_eq!(
        unsafe { abi::fmi2_get_fmu_state::<Toy>(s.c, &mut state) },
        Fmi2Status::Ok
    );
    assert_eq!(state, handle);
    let reference = continue_run(&s, 5.0 * H, 5);
    assert_eq!(s.set_state(state), Fmi2Status::Ok);
    assert_eq!(continue_run(&s, 5.0 * H, 5), reference);
    // Deserializing into an existing state overwrites it in place too.
    let time_at_10 = s.last_successful_time().expect("time");
    let bytes_at_10 = s.serialize(s.get_state());
    let mut target = state;
    assert_eq!(
        s.deserialize_into(&bytes_at_10, &mut target),
        Fmi2Status::Ok
    );
    assert_eq!(target, state);
    assert_eq!(s.set_state(state), Fmi2Status::Ok);
    assert_eq!(s.last_successful_time(), Ok(time_at_10));
    // Freeing sets the pointer to NULL; the freed handle is unknown afterwards.
    assert_eq!(s.free_state(&mut state), Fmi2Status::Ok);
    assert!(state.is_null());
    assert_eq!(s.set_state(handle), Fmi2Status::Error);
    assert!(s.log.take()[0]
        .message
        .contains("was not created by this instance, or was freed already"));
}

#[test]
fn serialize_needs_the_announced_size_and_tolerates_a_trailing_nul() {
    let s = Session::<Toy>::started(0.0);
    let state = s.get_state();
    let bytes = s.serialize(state);
    let mut short = vec![0u8; bytes.len() - 1];
    let status = unsafe {
        abi::fmi2_serialize_fmu_state::<Toy>(s.c, state, short.as_mut_ptr().cast(), short.len())
    };
    assert_eq!(status, Fmi2Status::Error);
    assert!(s.log.take()[0]
        .message
        .contains(&format!("the serialized state needs {}", bytes.len())));
    // fmpy before 0.3 passes the buffer of a C string: one NUL more.
    let mut with_nul = bytes.clone();
    with_nul.push(0);
    assert!(s.deserialize(&with_nul).is_ok());
}

#[test]
fn damaged_or_foreign_serialized_states_are_refused_with_the_reason() {
    let s = Session::<Toy>::started(0.0);
    continue_run(&s, 0.0, 3);
    let good = s.serialize(s.get_state());
    let check = |bytes: &[u8], text: &str, what: &str| {
        assert_eq!(s.deserialize(bytes), Err(Fmi2Status::Error), "{what}");
        let lines = s.log.take();
        assert_eq!(lines.len(), 1, "{what}: {lines:?}");
        assert!(
            lines[0].message.starts_with("fmi2DeSerializeFMUstate: "),
            "{what}"
        );
        assert!(
            lines[0].message.contains(text),
            "{what}: {:?} lacks {text:?}",
            lines[0].message
        );
    };
    for len in 0..good.len() {
        check(&good[..len], "truncated", &format!("truncated to {len}"));
    }
    for at in 0..good.len() {
        let mut damaged = good.clone();
        damaged[at] ^= 0x10;
        assert_eq!(s.deserialize(&damaged), Err(Fmi2Status::Error), "byte {at}");
        s.log.clear();
    }
    let mut damaged = good.clone();
    let last_payload_byte = good.len() - 9;
    damaged[last_payload_byte] ^= 0x01;
    check(&damaged, "corrupt (checksum mismatch)", "payload bit");
    let mut noise: Vec<u8> = (0..good.len()).map(|i| (i * 131 % 251) as u8).collect();
    check(&noise, "wrong magic", "noise");
    noise[..8].copy_from_slice(b"PPFMI2ST");
    check(&noise, "", "noise behind the magic");
    let mut trailing = good.clone();
    trailing.extend_from_slice(&[0, 0, 7]);
    check(
        &trailing,
        "followed by 1 unexpected non-zero bytes",
        "trailing",
    );

    let other = Session::<Other>::started(0.0);
    check(
        &other.serialize(other.get_state()),
        "belongs to another model (\"Other\")",
        "other model",
    );
    let v2 = Session::<ToyV2>::started(0.0);
    check(
        &v2.serialize(v2.get_state()),
        "state version 2, this FMU reads version 1",
        "other version",
    );

    // A refused deserialization leaves an existing target state as it was.
    let mut target = s.get_state();
    let handle = target;
    let reference = continue_run(&s, 3.0 * H, 4);
    assert_eq!(
        s.deserialize_into(&good[..10], &mut target),
        Fmi2Status::Error
    );
    assert_eq!(target, handle);
    assert_eq!(s.set_state(target), Fmi2Status::Ok);
    assert_eq!(continue_run(&s, 3.0 * H, 4), reference);
}

#[test]
fn fmu_states_of_other_instances_are_refused() {
    let a = Session::<Toy>::started(0.0);
    let b = Session::<Toy>::started(0.0);
    let other = Session::<Other>::started(0.0);
    let state_of_a = a.get_state();
    let state_of_other = other.get_state();
    assert_eq!(b.set_state(state_of_a), Fmi2Status::Error);
    assert_eq!(b.set_state(state_of_other), Fmi2Status::Error);
    let mut size = 0;
    assert_eq!(
        unsafe { abi::fmi2_serialized_fmu_state_size::<Toy>(b.c, state_of_other, &mut size) },
        Fmi2Status::Error
    );
    let mut foreign = state_of_other;
    assert_eq!(b.free_state(&mut foreign), Fmi2Status::Error);
    assert_eq!(foreign, state_of_other, "a refused free leaves the pointer");
    // The states still belong to their instances and work there.
    assert_eq!(a.set_state(state_of_a), Fmi2Status::Ok);
    assert_eq!(other.set_state(state_of_other), Fmi2Status::Ok);
    // Moving a state between instances goes through serialization.
    let moved = b.deserialize(&a.serialize(state_of_a)).expect("moved");
    assert_eq!(b.set_state(moved), Fmi2Status::Ok);
}

#[test]
fn set_fmu_state_recovers_from_error() {
    let s = Session::<Toy>::new();
    let instantiated = s.get_state();
    assert_eq!(s.set_real(vr::K, 0.0), Fmi2Status::Ok);
    assert_eq!(s.setup(0.0, None), Fmi2Status::Ok);
    assert_eq!(s.enter_init(), Fmi2Status::Ok);
    assert_eq!(s.exit_init(), Fmi2Status::Error);
    assert_eq!(s.set_state(instantiated), Fmi2Status::Ok);
    assert_eq!(s.state_name(), "Instantiated");
    assert_eq!(s.setup(0.0, None), Fmi2Status::Ok);
    assert_eq!(s.enter_init(), Fmi2Status::Ok);
    assert_eq!(s.exit_init(), Fmi2Status::Ok);
}
