// The config keys of the intrinsic truth (docs/CONFIG.md, docs/INTRINSIC.md):
// snapshot.omega_true: intrinsic, snapshot.series, snapshot.re_kpc and
// tw.bar_half_length_kpc: intrinsic[:criterion]; their round trip through
// the resolved config and every rejection.
#include <catch2/catch.hpp>
#include <fstream>

#include "pipelines/config_loader.hpp"
#include "pipelines/tasks.hpp"
#include "test_support.hpp"
#include "twcore/error.hpp"

using namespace pipelines;
using Catch::Matchers::Contains;

namespace {

CampaignConfig load_text(const twmock_test::ScratchDir& dir, const std::string& yaml) {
  const auto path = dir / "c.yaml";
  std::ofstream(path) << yaml;
  return load_campaign_config(path, {});
}

std::string plan_error(const twmock_test::ScratchDir& dir, const std::string& yaml) {
  try {
    plan_campaign(load_text(dir, yaml));
  } catch (const twcore::ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST_CASE("intrinsic keys parse, and come back from the resolved config", "[config][intrinsic]") {
  twmock_test::ScratchDir dir("intrinsic-config");
  const CampaignConfig c =
      load_text(dir,
                "snapshot:\n  path: s.hdf5\n  omega_true: intrinsic\n"
                "  series: [a.hdf5, b.hdf5]\n  re_kpc: intrinsic\n"
                "tw:\n  bar_half_length_kpc: intrinsic:contrast\n  bar_ellipticity: intrinsic\n");
  const RunConfig& r = c.base;
  CHECK(r.snapshot.omega_true_intrinsic);
  CHECK_FALSE(r.snapshot.omega_true);
  CHECK(r.snapshot.series == std::vector<std::string>{"a.hdf5", "b.hdf5"});
  CHECK(r.snapshot.re_intrinsic);
  CHECK(r.bar_length_intrinsic == "contrast");
  CHECK(r.bar_ellipticity_intrinsic);
  CHECK(r.uses_intrinsic());
  // The resolved config, loaded again, is the same config.
  const std::string yaml = c.resolved_yaml();
  CHECK_THAT(yaml, Contains("intrinsic:contrast") && Contains("a.hdf5"));
  const CampaignConfig again = load_text(dir, yaml);
  CHECK(again.resolved_yaml() == yaml);
  CHECK(again.base.bar_length_intrinsic == "contrast");
  SECTION("plain values still work, and a glob is one string") {
    const CampaignConfig d =
        load_text(dir,
                  "snapshot:\n  path: s.hdf5\n  omega_true: 36.3\n  series: 'snaps/*.hdf5'\n"
                  "tw:\n  bar_half_length_kpc: intrinsic\n");
    CHECK(*d.base.snapshot.omega_true == 36.3);
    CHECK_FALSE(d.base.snapshot.omega_true_intrinsic);
    CHECK(d.base.snapshot.series == std::vector<std::string>{"snaps/*.hdf5"});
    CHECK(d.base.bar_length_intrinsic == "consensus");  // the default criterion
    CHECK(d.base.snapshot.time_unit == "header");       // the default: the files' own
    CHECK(load_text(dir, "snapshot:\n  time_unit: Myr\n").base.snapshot.time_unit == "Myr");
    const CampaignConfig e = load_text(dir, "tw:\n  bar_half_length_kpc: 3.5\n  bar_ellipticity: 0.47\n");
    CHECK(e.base.tw.bar_half_length_kpc == 3.5);
    CHECK(e.base.tw.bar_ellipticity == 0.47);
    CHECK_FALSE(e.base.uses_intrinsic());
  }
}

TEST_CASE("intrinsic keys: each mistake is one line naming the key", "[config][intrinsic][input]") {
  twmock_test::ScratchDir dir("intrinsic-config-bad");
  const auto error_of = [&](const std::string& yaml) {
    try {
      load_text(dir, yaml);
    } catch (const twcore::ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  CHECK_THAT(
      error_of("tw:\n  bar_half_length_kpc: intrinsic:contrst\n"),
      Contains("tw.bar_half_length_kpc") && Contains("contrst") && Contains("did you mean 'contrast'"));
  CHECK_THAT(error_of("tw:\n  bar_half_length_kpc: -1\n"),
             Contains("tw.bar_half_length_kpc") && Contains(">= 0"));
  CHECK_THAT(error_of("snapshot:\n  omega_true: intrinsc\n"),
             Contains("snapshot.omega_true") && Contains("number"));
  CHECK_THAT(error_of("snapshot:\n  re_kpc: 0\n"), Contains("snapshot.re_kpc") && Contains("> 0"));
  CHECK_THAT(error_of("tw:\n  bar_ellipticity: 1.5\n"), Contains("tw.bar_ellipticity") && Contains("[0, 1]"));
  CHECK_THAT(error_of("snapshot:\n  series: {a: 1}\n"), Contains("snapshot.series") && Contains("string"));
  CHECK_THAT(error_of("intrinsic:\n  external_potential: 'burkert:mass_msun=1e11'\n"),
             Contains("intrinsic.external_potential") && Contains("burkert"));
  CHECK_THAT(error_of("intrinsic:\n  gravity_softening_kpc: 0\n"),
             Contains("intrinsic.gravity_softening_kpc") && Contains("> 0"));
  CHECK_THAT(error_of("snapshot:\n  time_unit: kpc\n"),
             Contains("snapshot.time_unit") && Contains("'kpc': not a time unit") && Contains("Myr"));
  // snapshot.series without the intrinsic Omega_p, or with the built-in model.
  CHECK_THAT(plan_error(dir, "snapshot:\n  path: s.hdf5\n  series: [a.hdf5, b.hdf5]\n"),
             Contains("snapshot.series") && Contains("snapshot.omega_true: intrinsic"));
  CHECK_THAT(plan_error(dir, "snapshot:\n  omega_true: intrinsic\n  series: [a.hdf5, b.hdf5]\n"),
             Contains("snapshot.series") && Contains("snapshot.path"));
}
