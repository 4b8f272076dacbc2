// The registry of the shared corpus (support/corpus_registry.h): its own
// consistency, and its tags against the corpus' stats.json and README.md.
#include <catch2/catch.hpp>

#include "support/corpus_registry.h"
#include "support/test_meshes.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>

namespace corpus = scm::corpus;

namespace {

bool starts_with(const std::string& s, const std::string& prefix) { return s.rfind(prefix, 0) == 0; }

std::string tag_names(unsigned tags) {
  std::string out;
  for (unsigned bit = 1; bit != 0 && bit <= corpus::kHead; bit <<= 1)
    if (tags & bit) out += std::string(out.empty() ? "" : " ") + corpus::tag_name(static_cast<corpus::Tag>(bit));
  return out.empty() ? "(none)" : out;
}

/// The tags that stats.json decides, from its entry of one file.
unsigned tags_from_stats(const nlohmann::json& s) {
  const nlohmann::json& info = s.at("info");
  const std::string format = info.value("format", "");
  auto count = [&](const char* key) { return s.value(key, 0.0); };
  auto attribute = [&](const char* name) {
    if (!info.contains("attributes")) return false;
    for (const auto& a : info.at("attributes"))
      if (a.get<std::string>() == name) return true;
    return false;
  };
  bool planar = false;
  for (int axis = 0; axis < 3; ++axis)
    planar = planar || s.at("bbox_min").at(axis).get<double>() == s.at("bbox_max").at(axis).get<double>();
  unsigned t = 0;
  if (s.at("is_disk").get<bool>()) t |= corpus::kDisk;
  if (count("boundary_edges") == 0) t |= corpus::kClosed;
  if (count("boundary_loops") > 1) t |= corpus::kHoles;
  if (count("components") > 1) t |= corpus::kComponents;
  if (count("nonmanifold_edges") + count("nonmanifold_vertices") > 0) t |= corpus::kNonManifold;
  if (s.at("manifold") == "yes" && count("genus") > 0) t |= corpus::kHigherGenus;
  if (count("inconsistently_oriented_edges") > 0) t |= corpus::kMisoriented;
  if (planar) t |= corpus::kPlanar;
  if (info.value("texcoords", 0) > 0 || attribute("TEXCOORD_0")) t |= corpus::kTexcoords;
  if (info.value("normals", 0) > 0 || attribute("NORMAL")) t |= corpus::kNormals;
  if (count("duplicate_vertices") > 0) t |= corpus::kDuplicatePositions;
  if (count("unreferenced_vertices") > 0) t |= corpus::kUnreferenced;
  if (count("sliver_triangles_lt1deg") > 0) t |= corpus::kSlivers;
  if (count("zero_area_faces") > 0) t |= corpus::kZeroArea;
  if (starts_with(format, "glTF")) t |= corpus::kGltf;
  if (starts_with(format, "Draco") || info.value("draco_primitives", 0) > 0) t |= corpus::kDraco;
  return t;
}

}  // namespace

TEST_CASE("the corpus registry: unique names and files, disk/ tagged disk, the tests' disk list", "[registry]") {
  std::set<std::string> files, names;
  for (const corpus::Entry& e : corpus::entries()) {
    INFO(e.file);
    CHECK(files.insert(e.file).second);
    CHECK(names.insert(e.name).second);
    CHECK((starts_with(e.file, "disk/") || starts_with(e.file, "other/") || starts_with(e.file, "gltf/")));
    CHECK(e.has(corpus::kDisk) == starts_with(e.file, "disk/"));
    CHECK(corpus::find(e.file) == &e);
    CHECK(corpus::find(e.name) == &e);
    CHECK(corpus::path(e) == corpus::root() + "/" + e.file);
  }
  CHECK(names.count(std::string("")) == 0);
  CHECK(corpus::find("disk/no_such_mesh.obj") == nullptr);
  std::vector<std::string> disks;
  for (const corpus::Entry& e : corpus::with_tags(corpus::kDisk)) disks.push_back(e.file);
  CHECK(disks == scm::test::shared_disk_meshes());
  std::size_t all_disks = 0;  // with_tags may be cut short (SCM_TEST_CORPUS_FIRST); entries() never is
  for (const corpus::Entry& e : corpus::entries()) all_disks += e.has(corpus::kDisk) ? 1 : 0;
  CHECK(all_disks == 9);
  // A file the registry does not list is an error, not a skip.
  CHECK_THROWS_AS(scm::test::shared_corpus_file("disk/no_such_mesh.obj"), std::logic_error);
  CHECK_THROWS_AS(scm::test::shared_corpus_file("camel_b"), std::logic_error);  // a name, not a file
}

TEST_CASE("the corpus registry lists every file of stats.json with its tags, disks fewest triangles first",
          "[registry][corpus]") {
  if (!corpus::present()) {
    const std::string why = "the shared corpus is absent (" + corpus::root() + "): the registry's tags not checked";
    scm::test::record_skip(why);
    WARN("SKIPPED: " << why);
    return;
  }
  std::ifstream in(corpus::path("stats.json"));
  REQUIRE(in);
  const nlohmann::json stats = nlohmann::json::parse(in);
  for (const auto& [file, s] : stats.items()) {
    INFO(file);
    CHECK(corpus::find(file) != nullptr);
  }
  std::ifstream readme_in(corpus::path("README.md"));
  REQUIRE(readme_in);
  std::ostringstream readme;
  readme << readme_in.rdbuf();
  double previous_faces = 0;
  for (const corpus::Entry& e : corpus::entries()) {
    INFO(e.file);
    CHECK(std::filesystem::exists(corpus::path(e)));
    REQUIRE(stats.contains(e.file));
    const nlohmann::json& s = stats.at(e.file);
    const unsigned decided = e.tags & ~(corpus::kDerived | corpus::kHead);
    INFO("registry: " << tag_names(decided) << "; stats.json: " << tag_names(tags_from_stats(s)));
    CHECK(decided == tags_from_stats(s));
    // README.md's tables say DERIVED in a row of a derived file.
    const std::string text = readme.str(), row = "\n| " + std::string(e.file) + " | ";
    bool rows = false, derived = false;
    for (std::size_t at = text.find(row); at != std::string::npos; at = text.find(row, at + 1)) {
      rows = true;
      derived = derived || text.substr(at, text.find('\n', at + 1) - at).find("DERIVED") != std::string::npos;
    }
    CHECK(rows);
    CHECK(e.has(corpus::kDerived) == derived);
    if (e.has(corpus::kDisk)) {
      const double faces = s.at("F").get<double>();
      CHECK(faces > previous_faces);  // the order of Fig. 10: fewest triangles first
      previous_faces = faces;
    }
  }
}
