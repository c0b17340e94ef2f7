//! Estimators used for control: θ̂a, θ̂t and F̂eff from measured θm, Γcoup and Γa
//! (paper eqs (7)–(12)).

use super::arm::Arm;

/// What the estimators return.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Estimate {
    /// θ̂a, eq (7).
    pub theta_a: f64,
    /// θ̂t, eq (8).
    pub theta_t: f64,
    /// F̂eff by eq (9), free of any spring model.
    pub f_eff_model_free: f64,
    /// F̂eff by eq (12) = (5) at θ̂a; biased when e ≠ 0.
    pub f_eff_spring_model: f64,
}

impl Arm {
    /// ρ1 and ρ2 of eqs (10), (11).
    pub fn rho(&self) -> (f64, f64) {
        let m = self.masses;
        let mt = self.m_tip;
        let lam = self.lambda;
        let den = lam * (mt + m.m_la2);
        let rho1 = mt * self.g / den * (m.m_la2 - m.m_la1 - m.m_lg2 + m.m_lg1)
            + self.g / den * (m.m_la2 * m.m_lg1 - m.m_la1 * m.m_lg2);
        let rho2 = (mt + m.m_la1) / (self.length * (1.0 - lam) * lam * (mt + m.m_la2));
        (rho1, rho2)
    }

    /// Eqs (7), (8), (9) and (12) from θm, Γcoup, Γa.
    pub fn estimate(&self, theta_m: f64, gamma_coup: f64, gamma_a: f64) -> Estimate {
        let theta_a = self.attachment_angle(theta_m, gamma_coup, gamma_a);
        let theta_t = self.tip_angle(theta_m, gamma_coup, gamma_a);
        let (rho1, rho2) = self.rho();
        Estimate {
            theta_a,
            theta_t,
            f_eff_model_free: rho1 * theta_t.cos() - gamma_coup / self.l1 + rho2 * gamma_a,
            f_eff_spring_model: self.spring.paper_force(theta_m, theta_a),
        }
    }
}
