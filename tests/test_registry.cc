// The registries' additions (what a plugin's registrar commits): names are
// unique and well formed, an estimator's kind matches its create functions,
// and what is added is created by name like a built-in component. (The
// plugin loader end to end: tests/plugin_test.sh.)
#include <gtest/gtest.h>

#include "core/error.h"
#include "estimators/exact.h"
#include "estimators/observers/observer_registry.h"
#include "estimators/plugin.h"
#include "estimators/plugin_loader.h"
#include "estimators/registry.h"

namespace mubench {
namespace {

EstimatorInfo ExactUnder(const std::string& name) {
  EstimatorInfo info;
  info.name = name;
  info.description = "exact under another name";
  info.kind = "window";
  info.options = FindEstimator("exact")->options;
  info.create = CreateExact;
  return info;
}

TEST(Registry, AnAddedEstimatorIsCreatedByName) {
  const std::size_t before = Estimators().size();
  RegisterEstimator(ExactUnder("exact_again"));
  ASSERT_EQ(Estimators().size(), before + 1);
  EXPECT_EQ(Estimators().back().name, "exact_again");
  auto est = CreateEstimator("exact_again", {{"window", "500"}});
  ASSERT_NE(est, nullptr);
  EXPECT_EQ(est->Update(TireSample{}).status, MuStatus::kNoData);
  EXPECT_THROW(CreateEstimator("exact_again", {{"no_such_option", "1"}}), InputError);
}

TEST(Registry, RefusesTakenMalformedAndMismatchedEstimators) {
  EXPECT_THROW(RegisterEstimator(ExactUnder("lm")), InputError);  // built in
  RegisterEstimator(ExactUnder("mine"));
  try {
    RegisterEstimator(ExactUnder("mine"));
    FAIL() << "a name registered twice";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'mine' is already registered"), std::string::npos) << e.what();
  }
  for (const char* bad : {"", "Upper", "a b", "<script>", "../x", "a,b", "x\n"})
    EXPECT_THROW(RegisterEstimator(ExactUnder(bad)), InputError) << bad;
  EXPECT_THROW(RegisterEstimator(ExactUnder(std::string(65, 'a'))), InputError);
  auto kind = ExactUnder("kind_x");
  kind.kind = "batch";
  EXPECT_THROW(RegisterEstimator(kind), InputError);
  auto vehicle = ExactUnder("vehicle_x");
  vehicle.kind = "vehicle";  // with a tire-level create function only
  EXPECT_THROW(RegisterEstimator(vehicle), InputError);
  auto no_options = ExactUnder("no_options");
  no_options.options = nullptr;
  EXPECT_THROW(RegisterEstimator(no_options), InputError);
  EXPECT_EQ(FindEstimator("kind_x"), nullptr);
}

TEST(Registry, AnAddedObserverIsCreatedByNameAndNamesAreUnique) {
  ObserverInfo info;
  info.name = "truth_again";
  info.description = "the truth columns under another name";
  info.options = [] { return nlohmann::ordered_json::array(); };
  info.create = [](const OptionMap& o) { return CreateObserver("truth", o); };
  RegisterObserver(info);
  EXPECT_NE(CreateObserver("truth_again"), nullptr);
  EXPECT_THROW(RegisterObserver(info), InputError);
  info.name = "ukf";
  EXPECT_THROW(RegisterObserver(info), InputError);
  info.name = "Bad Name";
  EXPECT_THROW(RegisterObserver(info), InputError);
}

TEST(PluginLoader, MissingFilesAndNonPluginsAreInputErrors) {
  EXPECT_THROW(LoadPlugin("/no/such/plugin.so"), InputError);
  EXPECT_THROW(LoadPlugin(MUBENCH_TEST_DATA), InputError);  // a folder
  EXPECT_TRUE(LoadedPlugins().empty());
  // This build's tag carries its version and flavour.
  EXPECT_NE(std::string(MubenchAbiTag()).find("mubench " MUBENCH_VERSION " flavour=" MUBENCH_BUILD_FLAVOUR),
            std::string::npos);
}

}  // namespace
}  // namespace mubench
