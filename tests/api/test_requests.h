// Small hand-built requests shared by the api and cli tests.
#ifndef CDR_TESTS_API_TEST_REQUESTS_H_
#define CDR_TESTS_API_TEST_REQUESTS_H_

#include "cdr/v1/cdr.pb.h"

namespace cdr::testing {

inline void SetStdDev(v1::StateEstimate* s, double pos_m, double vel_mps) {
  v1::Kinematics* sd = s->mutable_std_dev();
  sd->set_x_m(pos_m);
  sd->set_vx_mps(vel_mps);
  sd->set_y_m(pos_m);
  sd->set_vy_mps(vel_mps);
}

// Horizontal, N = 6, paper ownship modes; ownship at the origin heading east
// at 200 m/s; one intruder 14 km ahead and 3.5 km north heading west at
// 200 m/s (single `state` estimate, paper intruder model). The current plan
// (CV) conflicts at steps 5-6; best-first resolves it (cost 4, seed 0) in a
// few milliseconds.
inline v1::ResolveRequest SmallHeadOnRequest() {
  v1::ResolveRequest r;
  v1::Encounter* e = r.mutable_encounter();
  e->set_horizon_steps(6);
  v1::Ownship* own = e->mutable_ownship();
  own->mutable_state()->mutable_mean()->set_vx_mps(200);
  SetStdDev(own->mutable_state(), 50, 2);
  own->mutable_process_noise()->set_horizontal_mps2(0.5);
  v1::Intruder* in = e->add_intruders();
  in->set_id("HEAD-ON");
  in->mutable_process_noise()->set_horizontal_mps2(1);
  v1::Kinematics* m = in->mutable_state()->mutable_mean();
  m->set_x_m(14000);
  m->set_y_m(3500);
  m->set_vx_mps(-200);
  SetStdDev(in->mutable_state(), 100, 3);
  return r;
}

}  // namespace cdr::testing

#endif  // CDR_TESTS_API_TEST_REQUESTS_H_
