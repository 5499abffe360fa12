//! The library's stable surface, `dtcheck::timestep`, as a solver calls
//! it: one point and batches, constants broadcast, errors that name the
//! point, and every batch path equal to the per-point one.

use dtcheck::criterion::{Params, Sampler};
use dtcheck::timestep::{
    dt, dt_batch, dt_batch_text, dt_correct, dt_f64, Columns, Error, Inputs, ParamError, ParamName,
};
use dtcheck::Arithmetic;

const WATER: Inputs = Inputs {
    a: 0.5,
    b: 0.5,
    c: 4.0,
    h: 1e-3,
    sigma: 0.0728,
    nu: 2.0,
    eta: 1e-3,
    rho: 998.2,
};

/// Columns of a sample spanning scenes and the binary64 extremes.
struct Sample {
    cols: [Vec<f64>; 8],
}

impl Sample {
    fn new(seed: u64, n: usize) -> Sample {
        let points: Vec<Params> = Sampler::new(seed).take(n).collect();
        let cols = std::array::from_fn(|k| {
            points
                .iter()
                .map(|p| p.get(ParamName::ALL[k]))
                .collect::<Vec<f64>>()
        });
        Sample { cols }
    }

    fn columns(&self) -> Columns<'_> {
        let [a, b, c, h, sigma, nu, eta, rho] = &self.cols;
        Columns {
            a,
            b,
            c,
            h,
            sigma,
            nu,
            eta,
            rho,
        }
    }

    fn point(&self, i: usize) -> Inputs {
        let [a, b, c, h, sigma, nu, eta, rho] = std::array::from_fn(|k| self.cols[k][i]);
        Inputs {
            a,
            b,
            c,
            h,
            sigma,
            nu,
            eta,
            rho,
        }
    }
}

#[test]
fn every_batch_kernel_is_the_per_point_value_bit_for_bit() {
    // More than one block of 1024, with a remainder.
    let sample = Sample::new(3, 5000);
    for arith in [Arithmetic::F64, Arithmetic::Correct, Arithmetic::F64Naive] {
        let mut out = vec![0.0; 5000];
        dt_batch(&sample.columns(), arith, &mut out).unwrap();
        for (i, got) in out.iter().enumerate() {
            let point = sample.point(i);
            let want = match dt(&point, arith) {
                Ok(d) => d.to_f64(),
                // Beyond the binary64 range the batch gives inf or 0.
                Err(Error::Range(_)) => {
                    assert!(
                        got.is_infinite() || *got == 0.0 || got.is_nan(),
                        "{arith} {i}"
                    );
                    continue;
                }
                Err(e) => panic!("{e}"),
            };
            assert_eq!(got.to_bits(), want.to_bits(), "{arith} at {point:?}");
            match arith {
                Arithmetic::F64 => assert_eq!(got.to_bits(), dt_f64(&point).unwrap().to_bits()),
                Arithmetic::Correct => {
                    assert_eq!(got.to_bits(), dt_correct(&point).unwrap().to_bits())
                }
                _ => {}
            }
        }
    }
}

#[test]
fn a_constant_column_is_broadcast_and_equals_the_full_column() {
    let h: Vec<f64> = (1..=3000).map(|i| i as f64 * 1e-6).collect();
    let broadcast = Columns {
        h: &h,
        ..Columns::constant(&WATER)
    };
    let full: [Vec<f64>; 8] = std::array::from_fn(|k| {
        if k == 3 {
            h.clone()
        } else {
            vec![Params::new(WATER).unwrap().get(ParamName::ALL[k]); h.len()]
        }
    });
    let [a, b, c, hh, sigma, nu, eta, rho] = &full;
    let columns = Columns {
        a,
        b,
        c,
        h: hh,
        sigma,
        nu,
        eta,
        rho,
    };
    for arith in [Arithmetic::F64, Arithmetic::Correct] {
        let (mut x, mut y) = (vec![0.0; h.len()], vec![0.0; h.len()]);
        dt_batch(&broadcast, arith, &mut x).unwrap();
        dt_batch(&columns, arith, &mut y).unwrap();
        assert_eq!(x, y);
        assert!(x.windows(2).all(|w| w[0] < w[1]), "Δt grows with H");
    }
    assert_eq!(
        dt_batch_text(&broadcast, "mpfr:80".parse().unwrap()).unwrap()[999],
        dt(&Inputs { h: h[999], ..WATER }, "mpfr:80".parse().unwrap())
            .unwrap()
            .to_string()
    );
}

#[test]
fn a_bad_point_is_named_by_its_index_in_every_path() {
    let sample = Sample::new(5, 3000);
    let mut cols = sample.cols.clone();
    cols[3][2100] = -1.0;
    let [a, b, c, h, sigma, nu, eta, rho] = &cols;
    let columns = Columns {
        a,
        b,
        c,
        h,
        sigma,
        nu,
        eta,
        rho,
    };
    let want = Error::ParameterAt {
        index: 2100,
        error: ParamError::NotPositive {
            name: ParamName::H,
            value: -1.0,
        },
    };
    let mut out = vec![0.0; 3000];
    for arith in ["f64", "correct", "f64-naive", "dd"] {
        assert_eq!(
            dt_batch(&columns, arith.parse().unwrap(), &mut out),
            Err(want.clone())
        );
    }
    assert_eq!(
        dt_batch_text(&columns, "mpfr:64".parse().unwrap()),
        Err(want.clone())
    );
    assert_eq!(columns.validate(), Err(want));
    for (k, bad) in [
        (5, 3.0),
        (4, -0.1),
        (6, f64::NAN),
        (0, f64::INFINITY),
        (7, 0.0),
    ] {
        let mut cols = sample.cols.clone();
        cols[k][7] = bad;
        let [a, b, c, h, sigma, nu, eta, rho] = &cols;
        let columns = Columns {
            a,
            b,
            c,
            h,
            sigma,
            nu,
            eta,
            rho,
        };
        assert!(
            matches!(columns.validate(), Err(Error::ParameterAt { index: 7, error }) if error.name() == ParamName::ALL[k]),
            "{k} {bad}"
        );
    }
    // −0 is zero: no surface tension, inviscid.
    let point = Inputs {
        sigma: -0.0,
        ..WATER
    };
    assert_eq!(dt_f64(&point).unwrap(), f64::INFINITY);
    let inviscid = Inputs { eta: -0.0, ..WATER };
    let mut one = [0.0];
    dt_batch(&Columns::constant(&inviscid), Arithmetic::Correct, &mut one).unwrap();
    assert_eq!(one[0], dt_correct(&Inputs { eta: 0.0, ..WATER }).unwrap());
}

#[test]
fn lengths_must_agree_and_the_output_must_have_room() {
    let h = [1e-3, 2e-3, 3e-3];
    let eta = [1e-3, 2e-3];
    let columns = Columns {
        h: &h,
        eta: &eta,
        ..Columns::constant(&WATER)
    };
    assert_eq!(
        columns.len(),
        Err(Error::ColumnLength {
            column: ParamName::Eta,
            len: 2,
            expected: 3
        })
    );
    let columns = Columns {
        h: &h,
        ..Columns::constant(&WATER)
    };
    assert_eq!(
        dt_batch(&columns, Arithmetic::F64, &mut [0.0; 2]),
        Err(Error::OutputLength {
            len: 2,
            expected: 3
        })
    );
    let empty = Columns {
        h: &[],
        a: &[],
        b: &[],
        c: &[],
        sigma: &[],
        nu: &[],
        eta: &[],
        rho: &[],
    };
    assert_eq!(empty.len(), Ok(0));
    assert_eq!(dt_batch(&empty, Arithmetic::Correct, &mut []), Ok(()));
}

#[test]
fn one_point_refuses_a_bound_beyond_the_arithmetic_and_no_limit_is_infinite() {
    let huge = Inputs {
        h: 1e300,
        sigma: 1e-300,
        eta: 1e300,
        rho: 1e300,
        ..WATER
    };
    assert!(matches!(dt_f64(&huge), Err(Error::Range(_))));
    assert!(matches!(dt_correct(&huge), Err(Error::Range(_))));
    let wide = dt(&huge, "mpfr:64".parse().unwrap()).unwrap();
    assert!(
        wide.is_limited() && wide.to_string().contains("e899"),
        "{wide}"
    );
    let none = dt(&Inputs { nu: 0.0, ..WATER }, Arithmetic::Correct).unwrap();
    assert!(!none.is_limited());
    assert_eq!(none.to_string(), "inf");
    assert!(matches!(
        dt_f64(&Inputs { nu: 1.5, ..WATER }),
        Err(Error::Parameter(ParamError::BadDimension { .. }))
    ));
}
