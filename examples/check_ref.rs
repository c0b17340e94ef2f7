use gravcomp::model::*;
fn main() {
    let link = Link {
        length: 2.02,
        flexural_rigidity: 841.78,
        mass: 0.27,
        m_la1: 0.117,
        m_la2: 0.032,
        m_lg1: 0.137,
        m_lg2: 0.080,
        l1_ref: 0.25,
    };
    for m in [1.83, 2.13, 2.43] {
        let sp = Spring {
            stiffness: 597.8,
            l1: 0.25,
            l_s: 0.297,
            pre_extension: 0.0,
        };
        let arm = Arm::new(&link, 9.81, m, sp);
        let none = arm.with_spring(Spring::none(0.25));
        let th = std::f64::consts::PI;
        let s0 = none.solve_static(th, None).unwrap();
        let s = arm.solve_static(th, None).unwrap();
        println!(
            "{m}: none {:.4} with {:.4} dt {:.5} F {:.3} f1 {:.4}",
            s0.gamma_coup,
            s.gamma_coup,
            s.theta_t - th,
            s.f_eff,
            arm.natural_frequency(&s).unwrap()
        );
    }
}
