cdr_cc_library(NAME probability
  SRCS monte_carlo_pc.cc pc_kernel.cc gaussian_ball.cc ball_batch.cc component_tree.cc exact_pc.cc exact_cylinder_pc.cc gaussian_cylinder.cc binomial_bound.cc
  HDRS pc_estimator.h monte_carlo_pc.h pc_kernel.h gaussian_ball.h ball_batch.h component_tree.h internal/ball_common.h exact_pc.h exact_cylinder_pc.h gaussian_cylinder.h binomial_bound.h composite_pc.h
  DEPS cdr::model cdr::prediction cdr::random absl::status absl::statusor)
# The kernel is built without FMA contraction so that its AVX2 and baseline
# clones give bit-identical counts (responses do not depend on the CPU).
set_source_files_properties(pc_kernel.cc PROPERTIES COMPILE_OPTIONS "-ffp-contract=off;-O3")
# The batched series likewise, and without errno from sqrt so its lane loops
# vectorise (nothing here reads errno).
set_source_files_properties(ball_batch.cc PROPERTIES COMPILE_OPTIONS
  "-ffp-contract=off;-O3;-fno-math-errno;-fopenmp-simd")
