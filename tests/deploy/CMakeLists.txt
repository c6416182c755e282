# Checks of deploy/ that run without a container engine or a cluster: promtool
# on the Prometheus config and alert rules (and their unit tests), YAML of every
# manifest, the Dockerfile's runtime libraries against the built binaries'
# NEEDED entries, the dashboard / alert metric names against a real cdr-server
# /metrics scrape (which also runs the image's HEALTHCHECK), a real Prometheus
# scraping a real server, and the rendered Kubernetes manifests against the API
# schemas. The image itself is built and run by scripts/container-smoke.sh.
set(_deploy ${PROJECT_SOURCE_DIR}/deploy)

find_program(CDR_DEPLOY_PROMTOOL promtool)
if(CDR_DEPLOY_PROMTOOL)
  add_test(NAME Deploy.PromtoolCheckConfig
    COMMAND ${CDR_DEPLOY_PROMTOOL} check config ${_deploy}/prometheus/prometheus.yml)
  add_test(NAME Deploy.PromtoolCheckRules
    COMMAND ${CDR_DEPLOY_PROMTOOL} check rules ${_deploy}/prometheus/alerts.yml)
  add_test(NAME Deploy.PromtoolTestRules
    COMMAND ${CDR_DEPLOY_PROMTOOL} test rules ${_deploy}/prometheus/alerts_test.yml)
  set_tests_properties(Deploy.PromtoolCheckConfig Deploy.PromtoolCheckRules
    Deploy.PromtoolTestRules PROPERTIES TIMEOUT 30)
else()
  cdr_test_dependency_missing("promtool not found (Debian package prometheus): Deploy.Promtool* tests not added")
endif()

# Debian's python3 (python3-yaml); a python3 earlier on PATH may not see it.
find_program(CDR_DEPLOY_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT CDR_DEPLOY_PYTHON)
  find_program(CDR_DEPLOY_PYTHON python3)
endif()
if(CDR_DEPLOY_PYTHON)
  set(_check ${CMAKE_CURRENT_SOURCE_DIR}/deploy_check.py)
  add_test(NAME Deploy.YamlWellFormed
    COMMAND ${CDR_DEPLOY_PYTHON} ${_check} yaml ${PROJECT_SOURCE_DIR})
  add_test(NAME Deploy.DockerfileRuntimeLibraries
    COMMAND ${CDR_DEPLOY_PYTHON} ${_check} dockerfile ${PROJECT_SOURCE_DIR}
            $<TARGET_FILE:cdr-server> $<TARGET_FILE:cdr-cli>)
  add_test(NAME Deploy.DashboardMetricsInScrape
    COMMAND ${CDR_DEPLOY_PYTHON} ${_check} scrape ${PROJECT_SOURCE_DIR} $<TARGET_FILE:cdr-server>)
  set_tests_properties(Deploy.YamlWellFormed Deploy.DockerfileRuntimeLibraries
    Deploy.DashboardMetricsInScrape PROPERTIES TIMEOUT 60)
  # kubectl kustomize + the pinned kubernetes-models schemas (node); skipped
  # until scripts/ci-k8s-models.sh (or npm ci --prefix tools/k8s-models) ran.
  add_test(NAME Deploy.KubernetesManifestsValidate
    COMMAND ${CDR_DEPLOY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/k8s_check.py ${PROJECT_SOURCE_DIR})
  set_tests_properties(Deploy.KubernetesManifestsValidate PROPERTIES TIMEOUT 120 SKIP_RETURN_CODE 77)
  # A real Prometheus (Debian's prometheus package) scraping a real cdr-server.
  find_program(CDR_DEPLOY_PROMETHEUS prometheus)
  if(CDR_DEPLOY_PROMETHEUS)
    add_test(NAME Deploy.PrometheusScrapesServerAndEvaluatesRules
      COMMAND ${CDR_DEPLOY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/prometheus_check.py
              ${PROJECT_SOURCE_DIR} $<TARGET_FILE:cdr-server> ${CDR_DEPLOY_PROMETHEUS})
    set_tests_properties(Deploy.PrometheusScrapesServerAndEvaluatesRules PROPERTIES TIMEOUT 180)
  else()
    cdr_test_dependency_missing("prometheus not found (Debian package prometheus): Deploy.Prometheus* test not added")
  endif()
else()
  cdr_test_dependency_missing("python3 not found: Deploy.Yaml/Dockerfile/Dashboard tests not added")
endif()

# The manifests' memory limits against the server's worst case (options as
# each manifest sets them, the memory model and the request cost model).
cdr_cc_test(NAME deploy_memory_test SRCS deploy_memory_test.cc
  DEPS cdr::api cdr::server_options cdr::testing)
target_compile_definitions(deploy_memory_test PRIVATE
  CDR_SOURCE_DIR_FALLBACK="${PROJECT_SOURCE_DIR}")
