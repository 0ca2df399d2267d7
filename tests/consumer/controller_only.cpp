// A user's program on the installed Learn2Drive's controller component alone (built with
// -DCONSUMER_CONTROLLER_ONLY=ON, where SUMO need not be installed): the human IDM and
// FollowerStopper step one observation. Prints what they computed; exits 1 on any failure.
#include <learn2drive/controller/follower_stopper.h>
#include <learn2drive/controller/idm.h>

#include <cmath>
#include <cstdio>
#include <exception>

int main() {
    try {
        const l2d::Observation obs{20.0, 10.0, 9.0};  // gap [m], own and leader speed [m/s]
        l2d::FollowerStopper fs;
        const double a_fs = fs.acceleration_mps2(obs, 0.1);
        const double a_idm = l2d::idm_acceleration_mps2(l2d::IdmParams{}, obs.gap_m, obs.speed_mps, obs.leader_speed_mps);
        if (!std::isfinite(a_fs) || !std::isfinite(a_idm)) {
            std::printf("not finite: follower_stopper %g, idm %g\n", a_fs, a_idm);
            return 1;
        }
        std::printf("follower_stopper %.6f m/s^2, idm %.6f m/s^2\n", a_fs, a_idm);
        return 0;
    } catch (const std::exception& e) {
        std::printf("error: %s\n", e.what());
        return 1;
    }
}
