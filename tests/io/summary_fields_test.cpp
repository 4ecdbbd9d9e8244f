// The table of summary.json's report fields: each declared once (no name, path or RunResult
// member twice), read from its path by read_run_result, and the reference page made from it.
#include "covsim/io/summary_fields.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "covsim/io/output_dir.hpp"
#include "covsim/io/run_results.hpp"
#include "support/files.hpp"

namespace covsim {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

std::vector<const SummaryField*> all_fields() {
  std::vector<const SummaryField*> out;
  for (const std::vector<SummaryField>* table : {&summary_metrics(), &summary_settings()})
    for (const SummaryField& f : *table) out.push_back(&f);
  return out;
}

TEST(SummaryFields, EachIsDeclaredOnce) {
  std::set<std::string> names, paths;
  std::vector<std::optional<double> RunResult::*> members;  // unordered: no std::less for them
  for (const SummaryField* f : all_fields()) {
    EXPECT_TRUE(names.insert(f->name).second) << f->name;
    EXPECT_TRUE(paths.insert(dotted(*f)).second) << dotted(*f);
    EXPECT_EQ(std::count(members.begin(), members.end(), f->value), 0) << f->name;
    members.push_back(f->value);
    EXPECT_FALSE(f->path.empty()) << f->name;
    EXPECT_NE(std::string(f->doc), "") << f->name;
  }
}

// A summary holding a distinct number at every declared path reads back each into its field;
// one without a field every covsim of schema 2 writes is refused, naming its path.
TEST(SummaryFields, TheReaderTakesEachFromItsPath) {
  const TempDir temp("summary_fields_reader");
  const fs::path dir = temp.path() / "run";
  fs::create_directories(dir);
  std::ofstream(dir / kRunMarker) << "covsim run\nstatus: complete\n";
  Json s = {{"schema_version", kSummarySchemaVersion},
            {"status", "complete"},
            {"failure", nullptr},
            {"interrupted_by", nullptr},
            {"scene", "small"},
            {"scene_hash", "0123456789abcdef"},
            {"seed", 1},
            {"command_line", Json::array({"covsim"})},
            {"overrides", Json::object()},
            {"host", "node7"},
            {"started_at", "2025-01-02T03:04:05Z"},
            {"ended_at", "2025-01-02T03:05:00Z"}};
  const std::vector<const SummaryField*> fields = all_fields();
  for (std::size_t k = 0; k < fields.size(); ++k) {
    Json* j = &s;
    for (const std::string& key : fields[k]->path) j = &(*j)[key];
    *j = 0.125 * static_cast<double>(k + 1);
  }
  std::ofstream(dir / "summary.json") << s.dump(2);
  const RunResult r = read_run_result(dir);
  for (std::size_t k = 0; k < fields.size(); ++k) {
    EXPECT_EQ(r.*fields[k]->value, 0.125 * static_cast<double>(k + 1)) << fields[k]->name;
  }

  for (const SummaryField* f : fields) {
    Json without = s;
    Json* parent = &without;
    for (std::size_t i = 0; i + 1 < f->path.size(); ++i) parent = &(*parent)[f->path[i]];
    parent->erase(f->path.back());
    std::ofstream(dir / "summary.json") << without.dump(2);
    if (f->always_written) {
      try {
        read_run_result(dir);
        ADD_FAILURE() << "a summary without " << dotted(*f) << " was read";
      } catch (const RunReadError& e) {
        EXPECT_NE(std::string(e.what()).find("field " + dotted(*f) + " is missing"),
                  std::string::npos)
            << e.what();
      }
    } else {
      EXPECT_EQ(read_run_result(dir).*f->value, std::nullopt) << dotted(*f);
    }
  }
}

TEST(SummaryFields, TheReferenceDocumentIsTheTable) {
  const std::string doc = read_file(std::string(COVSIM_SOURCE_DIR) + "/docs/summary-reference.md");
  EXPECT_EQ(doc, summary_reference_markdown())
      << "docs/summary-reference.md is stale: build/release/covsim summary-reference > "
         "docs/summary-reference.md";
  for (const SummaryField* f : all_fields())
    EXPECT_NE(doc.find("| `" + std::string(f->name) + "` | `" + dotted(*f) + "` |"),
              std::string::npos)
        << f->name;
}

}  // namespace
}  // namespace covsim
