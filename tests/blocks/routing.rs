//! Tests of `src/blocks/routing`: each block driven alone.

use fpiac::blocks::{Delay, Gain, Mux, Select, Sum, Switch, SwitchCriterion};
use fpiac::engine::{Block, Kind, Probe, Signal};

#[test]
fn delay_outputs_initial_then_the_previous_input() {
    let mut d = Probe::new(
        Delay::new(vec![1.0, 2.0]),
        &[Signal::new(2, Kind::Force)],
        0.1,
    )
    .unwrap();
    assert!(!d.ports()[0].feedthrough);
    assert_eq!(d.ports()[0].signal, Some(Signal::new(2, Kind::Force)));
    assert_eq!(d.step(&[&[5.0, 6.0]]).unwrap()[0], vec![1.0, 2.0]);
    assert_eq!(d.block.state, vec![5.0, 6.0]);
    assert_eq!(d.step(&[&[7.0, 8.0]]).unwrap()[0], vec![5.0, 6.0]);
    d.reset();
    assert_eq!(d.output(&[&[0.0, 0.0]]).unwrap()[0], vec![1.0, 2.0]);
}

#[test]
fn select_mux_gain_sum() {
    let s = Signal::new(3, Kind::Acceleration);
    let mut sel = Probe::new(Select::new(vec![2, 0]), &[s], 0.1).unwrap();
    assert_eq!(sel.step(&[&[1.0, 2.0, 3.0]]).unwrap()[0], vec![3.0, 1.0]);
    let mut mux = Probe::new(Mux::new(2), &[Signal::new(1, Kind::Acceleration), s], 0.1).unwrap();
    assert_eq!(
        mux.ports()[0].signal,
        Some(Signal::new(4, Kind::Acceleration))
    );
    assert_eq!(
        mux.step(&[&[9.0], &[1.0, 2.0, 3.0]]).unwrap()[0],
        vec![9.0, 1.0, 2.0, 3.0]
    );
    let e = Probe::new(Mux::new(2), &[s, Signal::new(1, Kind::Force)], 0.1)
        .unwrap_err()
        .to_string();
    assert_eq!(
        e,
        "input `u1`: is a force signal but `u0` is a acceleration signal: a mux joins signals of one kind"
    );
    let mut g = Probe::new(Gain::new(-2.0), &[s], 0.1).unwrap();
    assert_eq!(
        g.step(&[&[1.0, 0.0, -1.5]]).unwrap()[0],
        vec![-2.0, -0.0, 3.0]
    );
    // the output has the input's kind unless `kind` states another
    assert_eq!(g.ports()[0].signal, Some(s));
    let p = Signal::new(2, Kind::Position);
    let mut k = Probe::new(Gain::with_kind(50.0, Kind::Force), &[p], 0.1).unwrap();
    assert_eq!(k.ports()[0].signal, Some(Signal::new(2, Kind::Force)));
    assert_eq!(k.step(&[&[0.1, -0.2]]).unwrap()[0], vec![5.0, -10.0]);
    let mut sum = Probe::new(Sum::new(vec![1.0, -1.0]), &[s, s], 0.1).unwrap();
    assert_eq!(
        sum.step(&[&[1.0, 2.0, 3.0], &[0.5, 0.5, 0.5]]).unwrap()[0],
        vec![0.5, 1.5, 2.5]
    );
    let e = Probe::new(
        Sum::new(vec![1.0, 1.0]),
        &[s, Signal::new(2, Kind::Acceleration)],
        0.1,
    )
    .unwrap_err()
    .to_string();
    assert_eq!(
        e,
        "input `u1`: is acceleration[2] but the first input is acceleration[3]: a sum adds signals of one kind and dimension"
    );
    // a P and a D term of other kinds: the message names `kind:` on a Gain
    let e = Probe::new(
        Sum::new(vec![1.0, 1.0]),
        &[
            Signal::new(1, Kind::Position),
            Signal::new(1, Kind::Velocity),
        ],
        0.1,
    )
    .unwrap_err()
    .to_string();
    assert_eq!(
        e,
        "input `u1`: is velocity[1] but the first input is position[1]: a sum adds signals of one kind and dimension; where gains make the terms one kind (a P and a D term a force), state it with `kind:` on each `Gain` (`{\"Gain\": (k: ..., kind: Force)}`)"
    );
}

/// The three criteria of Simulink's Switch, written out by ordering (a NaN
/// is unordered: it passes only `u2 ~= 0`).
fn passes(criterion: SwitchCriterion, control: f64, threshold: f64) -> bool {
    use std::cmp::Ordering::{Equal, Greater};
    match criterion {
        SwitchCriterion::GreaterOrEqual => {
            matches!(control.partial_cmp(&threshold), Some(Greater | Equal))
        }
        SwitchCriterion::Greater => control.partial_cmp(&threshold) == Some(Greater),
        SwitchCriterion::NotZero => control.partial_cmp(&0.0) != Some(Equal),
    }
}

#[test]
fn a_switch_passes_u0_when_its_control_passes_the_criterion() {
    let data = Signal::new(2, Kind::Position);
    let (a, b) = ([1.0, 2.0], [-1.0, -2.0]);
    for criterion in [
        SwitchCriterion::GreaterOrEqual,
        SwitchCriterion::Greater,
        SwitchCriterion::NotZero,
    ] {
        let switch = Switch {
            criterion,
            ..Switch::new(0.5)
        };
        // one control component for the whole signal
        let ins = [data, Signal::new(1, Kind::Scalar), data];
        let mut p = Probe::new(switch.clone(), &ins, 0.1).unwrap();
        assert_eq!(p.ports()[0].signal, Some(data));
        assert!(p.ports()[0].feedthrough);
        for c in [-1.0, 0.0, 0.25, 0.5, 0.75, f64::NAN] {
            let want = if passes(criterion, c, 0.5) { a } else { b };
            assert_eq!(
                p.step(&[&a, &[c], &b]).unwrap()[0],
                want,
                "{criterion:?}, {c}"
            );
        }
        // a control per component
        let ins = [data, Signal::new(2, Kind::Velocity), data];
        let mut p = Probe::new(switch, &ins, 0.1).unwrap();
        for c in [[0.5, 0.0], [0.0, 0.75], [-2.0, f64::NAN]] {
            let want: Vec<f64> = (0..2)
                .map(|i| {
                    if passes(criterion, c[i], 0.5) {
                        a[i]
                    } else {
                        b[i]
                    }
                })
                .collect();
            assert_eq!(
                p.step(&[&a, &c, &b]).unwrap()[0],
                want,
                "{criterion:?}, {c:?}"
            );
        }
    }
    // the threshold and the criterion by default: control >= 0
    let mut p = Probe::new(Switch::new(0.0), &[Signal::new(1, Kind::Force); 3], 0.1).unwrap();
    assert_eq!(p.step(&[&[1.0], &[0.0], &[2.0]]).unwrap()[0], [1.0]);
    assert_eq!(p.step(&[&[1.0], &[-1e-300], &[2.0]]).unwrap()[0], [2.0]);
}

#[test]
fn a_switch_refuses_signals_of_two_types_and_a_control_of_a_third_size() {
    let two = Signal::new(2, Kind::Scalar);
    let e = Probe::new(
        Switch::new(0.0),
        &[
            two,
            Signal::new(1, Kind::Scalar),
            Signal::new(2, Kind::Force),
        ],
        0.1,
    )
    .unwrap_err();
    assert!(e.to_string().starts_with("input `u1`: "), "{e}");
    let e = Probe::new(
        Switch::new(0.0),
        &[two, Signal::new(3, Kind::Scalar), two],
        0.1,
    )
    .unwrap_err();
    assert!(
        e.to_string()
            .starts_with("input `control`: has 3 components"),
        "{e}"
    );
    let nan = Switch::new(f64::NAN);
    assert_eq!(nan.check_parameters()[0].param, "threshold");
}
