// The engines' speed update, semi-implicit Euler: over a tick of dt [s] a vehicle at speed v
// [m/s] with acceleration a [m/s^2] ends at
//   v' = max(0, v + a dt)   [m/s]   (no reversing; the position then advances by v' dt)
// as in the Euler engine (bridge/euler_engine.h) and SUMO's default Euler integration. Used by
// the Euler engine, by the bridge to turn an AV's acceleration into its commanded speed
// (bridge/cosim.cpp) and by training's differentiable rollouts (tools/train/svo_tensors.h); the
// safety filter's one-tick look-ahead assumes it (controller/safety_filter.h). Written once for
// every number type T (controller/number_ops.h): double in the bridge, torch::Tensor
// (elementwise) in training.
#pragma once

#include "number_ops.h"

namespace l2d {

template <class T>
T semi_implicit_speed_mps(const T& speed_mps, const T& accel_mps2, double dt_s) {
    return NumberOps<T>::zero_floor(speed_mps + accel_mps2 * dt_s);
}

}  // namespace l2d
