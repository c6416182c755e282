cdr_cc_library(NAME common
  HDRS status_macros.h linalg.h chunked_vector.h bit_key_index.h interrupt.h format.h json_text.h
       text_file.h
       cpu_dispatch.h
  DEPS absl::status absl::statusor absl::time Eigen3::Eigen)
