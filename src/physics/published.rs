//! Surface-tension time-step criteria from the literature, as pure
//! functions of the spacing and the fluid properties, each with its source;
//! and the mapping of the note's constants onto the Galusinski–Vigneaux
//! form, of which the note's bound (1.9) is an instance.
//!
//! All spacings are in m, densities in kg/m³, viscosities in Pa·s, surface
//! tensions in N/m; every result is a time in s.
//!
//! Free surface: the note models a liquid against vacuum, so wherever a
//! criterion sums or averages the two phases, [`Criterion::dt`] with no
//! outer fluid takes the second phase to have zero density and viscosity —
//! the liquid's own values alone (ρ̂ = ρ, μ̂ = μ, mean density ρ/2). This is
//! the reading under which Brackbill's two-phase bound becomes his stated
//! free-surface bound √(ρΔx³/(4πσ)).

use super::fluids::Fluid;
use super::scheme::Scheme;
use std::f64::consts::PI;

/// Brackbill, Kothe & Zemach (1992), free surface: √(ρΔx³/(4πσ)).
pub fn brackbill_free_surface(dx: f64, rho: f64, sigma: f64) -> f64 {
    (rho * dx.powi(3) / (4.0 * PI * sigma)).sqrt()
}

/// Brackbill, Kothe & Zemach (1992), two phases: √(ρ̄Δx³/(2πσ)) with the
/// mean density ρ̄ = (ρ₁ + ρ₂)/2.
pub fn brackbill(dx: f64, rho_1: f64, rho_2: f64, sigma: f64) -> f64 {
    let mean = 0.5 * (rho_1 + rho_2);
    (mean * dx.powi(3) / (2.0 * PI * sigma)).sqrt()
}

/// Basilisk `src/tension.h` and Gerris `src/tension.c`: √(ρ_m Δ³/(πσ))
/// with `rho_mean` the mean density of the two phases.
pub fn basilisk(delta: f64, rho_mean: f64, sigma: f64) -> f64 {
    (rho_mean * delta.powi(3) / (PI * sigma)).sqrt()
}

/// Denner & van Wachem (2015): Δt_σ = √((ρ_a + ρ_b)Δx³/(2πσ)).
pub fn denner_van_wachem_2015(dx: f64, rho_a: f64, rho_b: f64, sigma: f64) -> f64 {
    ((rho_a + rho_b) * dx.powi(3) / (2.0 * PI * sigma)).sqrt()
}

/// The constants (c₁, c₂) of the Galusinski–Vigneaux form.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GvConstants {
    /// c₁: weight of the capillary time squared τ_ρ².
    pub c1: f64,
    /// c₂: weight of the viscous time τ_μ.
    pub c2: f64,
}

/// The constants used in practice (Deshpande, Anumolu & Trujillo 2012):
/// c₁ = 0.01, c₂ = 10.
pub const GV_PRACTICE: GvConstants = GvConstants { c1: 0.01, c2: 10.0 };

/// Denner, Evrard & van Wachem (2022), fit to the capillary-wave test:
/// a₁ ≈ 1, a₂ ≈ 20 (returned as c₁ = a₁, c₂ = a₂).
pub const DEVW2022_CAPILLARY_WAVE: GvConstants = GvConstants { c1: 1.0, c2: 20.0 };

/// Galusinski & Vigneaux (2008): ½(c₂τ_μ + √(c₂²τ_μ² + 4c₁τ_ρ²)) with
/// τ_μ = μh/σ and τ_ρ = √(ρh³/σ).
pub fn galusinski_vigneaux(h: f64, rho: f64, mu: f64, sigma: f64, k: GvConstants) -> f64 {
    let tau_mu = mu * h / sigma;
    let tau_rho_sq = rho * h.powi(3) / sigma;
    gv_form(k.c2 * tau_mu, k.c1 * tau_rho_sq)
}

/// ½(v + √(v² + 4w)) = v/2 + √(v²/4 + w): the shared shape of the note's
/// bound and of both Galusinski–Vigneaux-type criteria.
fn gv_form(v: f64, w: f64) -> f64 {
    let half = 0.5 * v;
    half + half.hypot(w.sqrt())
}

/// Denner, Evrard & van Wachem (2022): ½(a₂τ_vc + √(a₂²τ_vc² + 4a₁τ_σ²))
/// with τ_σ = √(ρ̂λ³/σ), τ_vc = μ̂λ/σ and λ = 2Δx; `rho_hat` = ρ_a + ρ_b
/// and `mu_hat` = μ_a + μ_b. Fitted for an implicit, coupled scheme.
pub fn denner_evrard_van_wachem_2022(
    dx: f64,
    rho_hat: f64,
    mu_hat: f64,
    sigma: f64,
    a: GvConstants,
) -> f64 {
    let lambda = 2.0 * dx;
    let tau_vc = mu_hat * lambda / sigma;
    let tau_sigma_sq = rho_hat * lambda.powi(3) / sigma;
    gv_form(a.c2 * tau_vc, a.c1 * tau_sigma_sq)
}

/// Morris (2000), SPH: 0.25·√(ρh³/(2πσ)) with h the smoothing length.
pub fn morris_2000(h: f64, rho: f64, sigma: f64) -> f64 {
    0.25 * (rho * h.powi(3) / (2.0 * PI * sigma)).sqrt()
}

/// The note's (1.9) as a Galusinski–Vigneaux criterion with h = H, μ = η:
/// c₁ = AB/ν and c₂ = ABC/ν (so c₂/c₁ = C).
pub fn note_as_galusinski_vigneaux(scheme: &Scheme) -> GvConstants {
    let ab_over_nu = scheme.a * scheme.b / scheme.nu();
    GvConstants {
        c1: ab_over_nu,
        c2: ab_over_nu * scheme.c,
    }
}

/// A published criterion, to evaluate uniformly for a fluid.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Criterion {
    /// Brackbill, Kothe & Zemach 1992.
    Brackbill,
    /// Basilisk / Gerris.
    Basilisk,
    /// Denner & van Wachem 2015.
    DennerVanWachem2015,
    /// Galusinski & Vigneaux 2008 with c₁ = 0.01, c₂ = 10.
    GalusinskiVigneaux,
    /// Denner, Evrard & van Wachem 2022, capillary-wave fit.
    DennerEvrardVanWachem2022,
    /// Morris 2000 (SPH), with the smoothing length taken equal to the spacing.
    Morris2000,
}

impl Criterion {
    /// Every criterion, oldest form first.
    pub const ALL: [Criterion; 6] = [
        Criterion::Brackbill,
        Criterion::Basilisk,
        Criterion::DennerVanWachem2015,
        Criterion::GalusinskiVigneaux,
        Criterion::DennerEvrardVanWachem2022,
        Criterion::Morris2000,
    ];

    /// A short name for legends and tables.
    pub fn label(self) -> &'static str {
        match self {
            Criterion::Brackbill => "Brackbill, Kothe & Zemach 1992",
            Criterion::Basilisk => "Basilisk / Gerris",
            Criterion::DennerVanWachem2015 => "Denner & van Wachem 2015",
            Criterion::GalusinskiVigneaux => "Galusinski & Vigneaux 2008",
            Criterion::DennerEvrardVanWachem2022 => "Denner, Evrard & van Wachem 2022",
            Criterion::Morris2000 => "Morris 2000 (SPH)",
        }
    }

    /// The formula, as written in the source, for captions.
    pub fn formula(self) -> &'static str {
        match self {
            Criterion::Brackbill => "√(ρ̄Δx³/(2πσ)), ρ̄ = (ρ₁+ρ₂)/2; free surface √(ρΔx³/(4πσ))",
            Criterion::Basilisk => "√(ρ_m Δ³/(πσ)), ρ_m the mean density",
            Criterion::DennerVanWachem2015 => "√((ρ_a+ρ_b)Δx³/(2πσ))",
            Criterion::GalusinskiVigneaux => {
                "½(c₂τ_μ + √(c₂²τ_μ² + 4c₁τ_ρ²)), τ_μ = μh/σ, τ_ρ = √(ρh³/σ), c₁ = 0.01, c₂ = 10"
            }
            Criterion::DennerEvrardVanWachem2022 => {
                "½(a₂τ_vc + √(a₂²τ_vc² + 4a₁τ_σ²)), τ_σ = √(ρ̂λ³/σ), τ_vc = μ̂λ/σ, λ = 2Δx, a₁ = 1, a₂ = 20"
            }
            Criterion::Morris2000 => "0.25·√(ρh³/(2πσ)), h the smoothing length",
        }
    }

    /// The publication or code the criterion comes from.
    pub fn source(self) -> &'static str {
        match self {
            Criterion::Brackbill => {
                "J. U. Brackbill, D. B. Kothe, C. Zemach, J. Comput. Phys. 100 (1992) 335–354"
            }
            Criterion::Basilisk => "Basilisk src/tension.h; Gerris src/tension.c",
            Criterion::DennerVanWachem2015 => {
                "F. Denner, B. G. M. van Wachem, J. Comput. Phys. 285 (2015) 24–40"
            }
            Criterion::GalusinskiVigneaux => {
                "C. Galusinski, P. Vigneaux, J. Comput. Phys. 227 (2008) 6140–6164; \
                 c₁, c₂ as used by Deshpande, Anumolu & Trujillo, Comput. Sci. Disc. 5 (2012) 014016"
            }
            Criterion::DennerEvrardVanWachem2022 => {
                "F. Denner, F. Evrard, B. G. M. van Wachem, J. Comput. Phys. (2022), \
                 doi 10.1016/j.jcp.2022.111128"
            }
            Criterion::Morris2000 => "J. P. Morris, Int. J. Numer. Meth. Fluids 33 (2000)",
        }
    }

    /// The criterion for `liquid` at spacing `dx` (in m), in s. With no
    /// `outer` fluid the surface is free (the outer phase has zero density
    /// and viscosity, see the module documentation); σ is the liquid's.
    pub fn dt(self, dx: f64, liquid: &Fluid, outer: Option<&Fluid>) -> f64 {
        let (rho_b, mu_b) = outer.map_or((0.0, 0.0), |o| (o.rho, o.eta));
        let (rho, mu, sigma) = (liquid.rho, liquid.eta, liquid.sigma);
        match self {
            Criterion::Brackbill if outer.is_none() => brackbill_free_surface(dx, rho, sigma),
            Criterion::Brackbill => brackbill(dx, rho, rho_b, sigma),
            Criterion::Basilisk => basilisk(dx, 0.5 * (rho + rho_b), sigma),
            Criterion::DennerVanWachem2015 => denner_van_wachem_2015(dx, rho, rho_b, sigma),
            // Galusinski–Vigneaux and Morris are one-fluid criteria: the
            // liquid's values, whatever surrounds it.
            Criterion::GalusinskiVigneaux => galusinski_vigneaux(dx, rho, mu, sigma, GV_PRACTICE),
            Criterion::DennerEvrardVanWachem2022 => denner_evrard_van_wachem_2022(
                dx,
                rho + rho_b,
                mu + mu_b,
                sigma,
                DEVW2022_CAPILLARY_WAVE,
            ),
            Criterion::Morris2000 => morris_2000(dx, rho, sigma),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::criterion::{bound, Scaled};
    use crate::physics::fluid;

    fn close(got: f64, want: f64, rel: f64) {
        assert!(
            ((got - want) / want).abs() <= rel,
            "got {got:e}, want {want:e}"
        );
    }

    // Reference values by hand in python3 (math.sqrt, math.pi), water
    // σ = 0.07286, ρ = 998.2, μ = 1.002e-3 at Δx = 1e-3:
    //   sqrt(rho*dx**3/(4*pi*s))                 = 0.001044141283411886
    //   sqrt((rho+1.204)/2*dx**3/(2*pi*s))       = 0.0010447708001672194
    //   sqrt(rho/2*dx**3/(pi*s))                 = 0.0014766387640347384
    //   tm=mu*dx/s; tr2=rho*dx**3/s
    //   0.5*(10*tm+sqrt(100*tm*tm+4*0.01*tr2))    = 0.00044523336869362355
    //   lam=2*dx: 0.5*(20*tv+sqrt(400*tv*tv+4*ts2)) = 0.010747756751696208
    //   0.25*sqrt(rho*dx**3/(2*pi*s))            = 0.0003691596910086846
    #[test]
    fn water_free_surface_values() {
        let water = fluid("water").unwrap();
        let air = fluid("air").unwrap();
        let dx = 1e-3;
        let dt = |c: Criterion| c.dt(dx, water, None);
        close(dt(Criterion::Brackbill), 0.001044141283411886, 1e-14);
        close(
            Criterion::Brackbill.dt(dx, water, Some(air)),
            0.0010447708001672194,
            1e-14,
        );
        close(dt(Criterion::Basilisk), 0.0014766387640347384, 1e-14);
        close(
            dt(Criterion::DennerVanWachem2015),
            0.0014766387640347384,
            1e-14,
        );
        close(
            dt(Criterion::GalusinskiVigneaux),
            0.00044523336869362355,
            1e-14,
        );
        close(
            dt(Criterion::DennerEvrardVanWachem2022),
            0.010747756751696208,
            1e-14,
        );
        close(dt(Criterion::Morris2000), 0.0003691596910086846, 1e-14);
    }

    // Glycerol σ = 0.0634, ρ = 1261, μ = 1.41 at Δx = 1e-4 (viscous side):
    //   GV: 0.022239756577328216; DEvW 2022: 0.08896077915279782
    #[test]
    fn glycerol_viscous_values() {
        let glycerol = fluid("glycerol").unwrap();
        close(
            Criterion::GalusinskiVigneaux.dt(1e-4, glycerol, None),
            0.022239756577328216,
            1e-14,
        );
        close(
            Criterion::DennerEvrardVanWachem2022.dt(1e-4, glycerol, None),
            0.08896077915279782,
            1e-14,
        );
    }

    #[test]
    fn the_note_is_galusinski_vigneaux_with_mapped_constants() {
        let scheme = Scheme::default();
        let k = note_as_galusinski_vigneaux(&scheme);
        assert_eq!((k.c1, k.c2), (0.125, 0.5));
        for name in ["water", "glycerol", "mercury", "liquid-steel"] {
            let f = fluid(name).unwrap();
            for h in [1e-7, 1e-5, 1e-3, 1e-1] {
                let p = scheme.params(f, h).unwrap();
                let note = bound::<Scaled<f64>>(&p, ()).limit().unwrap().dt.0;
                close(
                    galusinski_vigneaux(h, f.rho, f.eta, f.sigma, k),
                    note,
                    1e-15,
                );
            }
        }
    }

    #[test]
    fn capillary_limit_is_brackbill_when_ab_over_nu_is_one_over_four_pi() {
        let water = fluid("water").unwrap();
        // A·B/ν = 1/(4π) with ν = 2: A = 1, B = 1/(2π).
        let scheme = Scheme {
            a: 1.0,
            b: 1.0 / (2.0 * PI),
            c: 4.0,
            dimensions: 3,
        };
        let inviscid = Fluid { eta: 0.0, ..*water };
        for h in [1e-6, 1e-3, 1.0] {
            let p = scheme.params(&inviscid, h).unwrap();
            let note = bound::<Scaled<f64>>(&p, ()).limit().unwrap().dt.0;
            close(
                note,
                brackbill_free_surface(h, water.rho, water.sigma),
                4e-16,
            );
        }
    }

    #[test]
    fn basilisk_equals_denner_van_wachem_and_exceeds_brackbill_by_root_two() {
        let water = fluid("water").unwrap();
        let b = Criterion::Basilisk.dt(1e-4, water, None);
        close(
            Criterion::DennerVanWachem2015.dt(1e-4, water, None),
            b,
            1e-15,
        );
        close(
            b / Criterion::Brackbill.dt(1e-4, water, None),
            2f64.sqrt(),
            1e-15,
        );
    }

    #[test]
    fn every_criterion_has_a_source_and_a_formula() {
        for c in Criterion::ALL {
            assert!(!c.source().is_empty() && !c.formula().is_empty() && !c.label().is_empty());
        }
    }
}
