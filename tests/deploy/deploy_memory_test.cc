// The deploy manifests' memory limits against the server's worst case: the
// options each manifest gives the server (its CDR_* environment, defaults
// otherwise) through the real flag parser, the memory model of
// server/options.h (WorstCaseMemoryBytes) and the request cost model
// (core/resolver/request_cost.h): the limit must hold the worst case, and
// every bundled scenario must still be admitted under those options.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "api/engine.h"
#include "api/json.h"
#include "core/resolver/request_cost.h"
#include "server/options.h"

namespace cdr {
namespace {

std::string SourceDir() {
  const char* d = std::getenv("CDR_SOURCE_DIR");
  return d != nullptr ? d : CDR_SOURCE_DIR_FALLBACK;
}

std::string Read(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// "1Gi", "768Mi", "1g", "512m" -> bytes; 0 when not understood.
uint64_t Quantity(const std::string& q) {
  std::smatch m;
  if (!std::regex_match(q, m, std::regex(R"re(\s*"?(\d+)(Gi|Mi|Ki|g|m|k|G|M)?"?\s*)re"))) return 0;
  const uint64_t n = std::stoull(m[1]);
  const std::string u = m[2];
  if (u == "Gi" || u == "g") return n << 30;
  if (u == "Mi" || u == "m") return n << 20;
  if (u == "Ki" || u == "k") return n << 10;
  if (u == "G") return n * 1000'000'000;
  if (u == "M") return n * 1000'000;
  return n;
}

struct Manifest {
  std::string name;
  uint64_t memory_limit = 0;  // bytes
  int workers = 0;            // 0 = hardware threads
  std::vector<std::pair<std::string, std::string>> env;  // CDR_* settings
};

// deploy/k8s/base/deployment.yaml: resources.limits.memory, the env list, and
// CDR_WORKERS from the CPU limit (resourceFieldRef limits.cpu).
Manifest Kubernetes() {
  Manifest m;
  m.name = "deploy/k8s/base/deployment.yaml";
  const std::string y = Read(SourceDir() + "/" + m.name);
  std::smatch s;
  if (std::regex_search(y, s, std::regex(R"re(limits:\s*\n\s*cpu:\s*"?(\d+)"?\s*\n\s*memory:\s*(\S+))re")))
  {
    m.workers = std::stoi(s[1]);
    m.memory_limit = Quantity(s[2]);
  }
  const std::regex pair(R"re(- name: (CDR_\w+)\s*\n\s*value:\s*"?([^"\n]*)"?)re");
  for (auto it = std::sregex_iterator(y.begin(), y.end(), pair); it != std::sregex_iterator(); ++it)
    m.env.emplace_back((*it)[1], (*it)[2]);
  return m;
}

// deploy/docker-compose.yml, service cdr: mem_limit and its environment map.
Manifest Compose() {
  Manifest m;
  m.name = "deploy/docker-compose.yml";
  const std::string y = Read(SourceDir() + "/" + m.name);
  const std::string cdr = y.substr(0, y.find("\n  prometheus:"));
  std::smatch s;
  if (std::regex_search(cdr, s, std::regex(R"(mem_limit:\s*(\S+))"))) m.memory_limit = Quantity(s[1]);
  const std::regex pair(R"re(\n\s+(CDR_\w+):\s*"?([^"\n]*)"?)re");
  for (auto it = std::sregex_iterator(cdr.begin(), cdr.end(), pair); it != std::sregex_iterator();
       ++it)
    m.env.emplace_back((*it)[1], (*it)[2]);
  for (const auto& [k, v] : m.env)
    if (k == "CDR_WORKERS") m.workers = std::atoi(v.c_str());
  return m;
}

// The server's options as the manifest sets them.
server::ServerOptions OptionsOf(const Manifest& m) {
  for (const auto& [k, v] : m.env) ::setenv(k.c_str(), v.c_str(), 1);
  const char* argv[] = {"cdr-server"};
  absl::StatusOr<server::ParsedFlags> f = server::ParseFlags(1, argv);
  for (const auto& [k, v] : m.env) ::unsetenv(k.c_str());
  EXPECT_TRUE(f.ok()) << f.status();
  return f.ok() ? f->options : server::ServerOptions{};
}

TEST(DeployMemory, ManifestLimitsHoldTheServersWorstCase) {
  for (const Manifest& m : {Kubernetes(), Compose()}) {
    SCOPED_TRACE(m.name);
    ASSERT_GT(m.memory_limit, 0u) << "no memory limit found";
    server::ServerOptions o = OptionsOf(m);
    const int workers =
        m.workers > 0 ? m.workers : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    absl::StatusOr<server::LimitOptions> limits = server::EffectiveLimits(o.limits, workers);
    ASSERT_TRUE(limits.ok()) << limits.status();
    o.limits = *limits;
    const uint64_t worst = server::WorstCaseMemoryBytes(o);
    std::printf("%s: limit %s, worst case %s (budget %llu MiB, %d workers x %llu MiB search)\n",
                m.name.c_str(), FormatBytes(m.memory_limit).c_str(), FormatBytes(worst).c_str(),
                static_cast<unsigned long long>(o.limits.memory_budget_mb), workers,
                static_cast<unsigned long long>(o.limits.search_memory_mb));
    EXPECT_LE(worst, m.memory_limit);

    // The budget is not so tight that the bundled scenarios are refused.
    const ResolverOptions base = server::BaseResolverOptions(o.limits);
    for (const auto& entry :
         std::filesystem::directory_iterator(SourceDir() + "/clients/scenarios/paper")) {
      absl::StatusOr<v1::ResolveRequest> r = api::ParseResolveRequestJson(Read(entry.path()));
      ASSERT_TRUE(r.ok()) << entry.path();
      absl::StatusOr<api::ConvertedRequest> c = api::ConvertResolveRequest(*r, base);
      ASSERT_TRUE(c.ok()) << entry.path();
      for (PcMethod method : {PcMethod::kMonteCarlo, PcMethod::kExact}) {
        c->options.pc_method = method;
        EXPECT_LE(EstimateRequestCost(c->encounter, c->options).bytes(),
                  o.limits.request_memory_mb << 20)
            << entry.path();
      }
    }
  }
}

}  // namespace
}  // namespace cdr
