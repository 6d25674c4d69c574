// The mesh contract (design §10, issue 15) on families the pipeline was not written against: a second random generator (tests/adversarial_domains.hpp) and aerofoils from published coordinates (tests/aerofoils.hpp); every outcome classed, every returned mesh checked afresh; `make soak` runs the long campaign.
#include <doctest/doctest.h>

#include <cstdlib>
#include <initializer_list>
#include <string>

#include "adversarial_domains.hpp"
#include "aerofoils.hpp"
#include "contract_families.hpp"
#include "domains.hpp"
#include "file_text.hpp"
#include "layout_run.hpp"

namespace {

// Today's counts of domains that meet the contract (see the test cases' comment).
constexpr int32_t kAdversarialOk = 191;
constexpr int32_t kAerofoilOk = 12;

void run_seed(uint64_t seed, cbtest::FamilyTally& tally) {
    const cbtest::AdversarialDomain d = cbtest::adversarial_domain(seed);
    cbtest::run_under_contract(d.name, d.text, tally);
}

cbtest::FamilyTally adversarial_slice(uint64_t first, int32_t count) {
    cbtest::FamilyTally tally;
    for (int32_t k = 0; k < count; ++k) run_seed(first + uint64_t(k), tally);
    return tally;
}

cbtest::FamilyTally adversarial_seeds(std::initializer_list<uint64_t> seeds) {
    cbtest::FamilyTally tally;
    for (uint64_t seed : seeds) run_seed(seed, tally);
    return tally;
}

cbtest::FamilyTally aerofoil_family(double size, bool family_members) {
    cbtest::FamilyTally tally;
    for (const cbtest::AerofoilCase& c : cbtest::aerofoil_cases(cbtest::aerofoil_root(), size))
        if (family_members || c.base.empty()) cbtest::run_under_contract(c.name, c.text(), tally);
    return tally;
}

}  // namespace

// Every returned mesh meets the contract and every check of the mesh tests (a returned mesh
// that does not is a bug, whatever the family). Where a domain is refused instead, the class
// of the refusal is counted: the goal is none, and the bounds below are today's counts, so
// that a change that loses a domain fails here. The figures are in the closing note of issue
// 15 and in docs/mesh.md.
TEST_CASE("mesh contract: 200 domains of the adversarial generator, every returned mesh keeping the contract") {
    const cbtest::FamilyTally t = adversarial_slice(0, 200);
    MESSAGE(t.table("adversarial seeds 0-199"));
    CHECK(t.count(cbtest::RunOutcome::invalid) == 0);
    CHECK(t.count(cbtest::RunOutcome::other_stage) == 0);
    CHECK(t.count(cbtest::RunOutcome::ok) >= kAdversarialOk);
}

TEST_CASE("mesh contract: aerofoils from published coordinates in box and circular far fields") {
    const cbtest::FamilyTally t = aerofoil_family(0.05, false);
    MESSAGE(t.table("aerofoils, size 0.05 chord"));
    CHECK(t.count(cbtest::RunOutcome::invalid) == 0);
    CHECK(t.count(cbtest::RunOutcome::other_stage) == 0);
    CHECK(t.count(cbtest::RunOutcome::ok) >= kAerofoilOk);
}

// What the soak found returned although broken, far from the origin: two meshes whose loop
// ran through a vertex a collapse had merged with one across a block more than a tenth of a
// size wide (an edge of one quad between two loops, the land beyond it uncovered: 269, 1892),
// and a corner on the wedge where a feature ends on a loop's side that the oracle did not
// see (724). Each is refused or returned keeping the contract, never returned broken.
TEST_CASE("mesh contract: the soak's findings are refused or kept, never returned broken") {
    const cbtest::FamilyTally t = adversarial_seeds({269, 724, 1892});
    MESSAGE(t.table("adversarial seeds 269, 724, 1892"));
    CHECK(t.count(cbtest::RunOutcome::invalid) == 0);
    CHECK(t.count(cbtest::RunOutcome::other_stage) == 0);
}

// Separatrices that landed within a size of a corner, on loop arcs of more divisions than that
// room holds (a block side of three divisions in a fifteenth of a size: edges of a fiftieth):
// the landings move along their loops (mesh_stage.cpp, spread_landings), and the meshes keep
// the contract. Each had a quad edge under 1/20 of its size before.
TEST_CASE("mesh contract: a landing beside a corner moves off it, and the mesh keeps the contract") {
    const cbtest::FamilyTally t = adversarial_seeds({423, 747, 812});
    MESSAGE(t.table("adversarial seeds 423, 747, 812"));
    CHECK(t.count(cbtest::RunOutcome::ok) == 3);
}

// The four reproducers, one of each failure class found outside the suite
// (tests/data/cases/README.md): each is meshed and keeps the contract.
TEST_CASE("mesh contract: the issue's reproducers are meshed and keep the contract") {
    cbtest::FamilyTally t;
    for (const char* name : {"duplicate_nodes", "inverted_after_untangling", "divisions_infeasible", "layout_not_quad"}) {
        const std::string path = cbtest::aerofoil_root() + "/tests/data/cases/" + name + ".cbg";
        cbtest::run_under_contract(name, cbtest::file_text(path), t);
    }
    MESSAGE(t.table("tests/data/cases"));
    CHECK(t.count(cbtest::RunOutcome::ok) == 4);
}

// The long campaign (`make soak`): 2,000 adversarial domains, the first generator's 300, and
// every aerofoil case with its scaled and turned copies at two sizes. Skipped by `make test`.
TEST_CASE("mesh contract: soak" * doctest::skip(true)) {
    const int32_t count = std::getenv("CB_SOAK_DOMAINS") ? std::atoi(std::getenv("CB_SOAK_DOMAINS")) : 2000;
    const cbtest::FamilyTally adversarial = adversarial_slice(0, count);
    MESSAGE(adversarial.table("adversarial seeds 0-" + std::to_string(count - 1)));
    cbtest::FamilyTally first;
    cbtest::Rng rng(777);
    for (int32_t k = 0; k < 300; ++k) {
        const uint64_t seed = rng.next();
        cbtest::Rng local(seed);
        cbtest::run_under_contract("seed " + std::to_string(seed), cbtest::render_cbg(cbtest::random_pipeline_domain(local)), first);
    }
    MESSAGE(first.table("the first generator, 300 domains (seed 777)"));
    for (double size : {0.03, 0.015}) MESSAGE(aerofoil_family(size, true).table("aerofoils, size " + std::to_string(size) + " chord"));
    CHECK(adversarial.count(cbtest::RunOutcome::invalid) == 0);
    CHECK(first.count(cbtest::RunOutcome::invalid) == 0);
}
