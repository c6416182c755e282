cdr_cc_library(NAME sector
  SRCS sector.cc sector_encounters.cc sector_predictions.cc detect_sector.cc resolve_sector.cc generate_sector.cc
       sector_cost.cc
  HDRS sector.h sector_encounters.h sector_predictions.h detect_sector.h resolve_sector.h generate_sector.h
       sector_cost.h
  DEPS cdr::resolver cdr::validation absl::status absl::statusor absl::strings absl::str_format absl::time)
