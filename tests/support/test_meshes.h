// Test fixtures: where the corpora are, and tiny meshes built in code.
#pragma once

#include "scm/core/mesh.h"
#include "support/corpus_registry.h"
#include "support/skip.h"

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace scm::test {

/// Path of a file of the shared real-mesh corpus (../shared/corpus, see
/// support/corpus_registry.h), or nullopt when the corpus or the file is
/// absent. Tests that need it call SKIP_WITHOUT_SHARED_CORPUS, which reports
/// the test case as skipped (support/skip.h) instead of passing silently.
/// Throws std::logic_error for a file the registry does not list (a typo
/// would otherwise be a test skipped for ever).
std::optional<std::string> shared_corpus_file(const std::string& relative);

/// Why a shared corpus file is not there, for the skip report.
std::string shared_corpus_missing(const std::string& relative);

/// The triangles of `m` as a RawMesh (faces in order), for validation.
RawMesh raw_of(const TriangleMesh& m);

/// Path of a file of the project's own corpus/ folder (always present).
std::string project_corpus_file(const std::string& relative);

/// The topological disks of the shared corpus in the order of Fig. 10 of the
/// paper's discussion (smallest first), relative to the corpus root: the
/// registry's entries tagged disk.
const std::vector<std::string>& shared_disk_meshes();

/// Calls `check` with every disk of shared_disk_meshes(), read and validated
/// (require_disk). When the shared corpus is absent it calls nothing and
/// records the test case as skipped, as SKIP_WITHOUT_SHARED_CORPUS does.
void for_each_shared_disk(const std::function<void(const std::string& name, const TriangleMesh& disk)>& check);

/// A regular triangulated grid of (nx x ny) quads on [0,w]x[0,h] (z = 0),
/// each quad split along its diagonal: a planar disk with exact counts.
TriangleMesh grid_mesh(int nx, int ny, double w = 1.0, double h = 1.0);

/// A torus (R = 1, r = 0.4) of nu x nv quads, two triangles each, shifted
/// by `offset`: closed, genus 1, outward oriented.
TriangleMesh torus_mesh(int nu, int nv, const Vec3& offset = Vec3(0, 0, 0));

/// grid_mesh(12, 9, 2, 1.5) bent into a gentle bump, written as OBJ to
/// `path` with texture coordinates equal to each point's x and y (so that,
/// interpolated at any point of the surface, they stay its x and y). The
/// tool tests and the library tests read the same bytes from it.
void write_bumpy_grid_with_uv(const std::string& path);

}  // namespace scm::test

/// Returns from the enclosing function, the test case recorded as skipped,
/// when the shared corpus file is absent.
#define SKIP_WITHOUT_SHARED_CORPUS(path_optional, relative)                       \
  if (!(path_optional)) {                                                         \
    const std::string scm_skip_why_ = scm::test::shared_corpus_missing(relative); \
    scm::test::record_skip(scm_skip_why_);                                        \
    WARN("SKIPPED: " << scm_skip_why_);                                           \
    return;                                                                       \
  }
