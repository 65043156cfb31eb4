// The LAMMPS-family files of a state: the read_data file holds every
// particle once by tag with its type, diameter, density, position and
// velocity; the scripts name the contact law; dumps have the dump custom
// layout. (The codes themselves run them in tests/cli/test_export_plot_cli.)
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>

#include <fmt/format.h>

#include "io/lammps_dump.hpp"
#include "io/lammps_export.hpp"

namespace fs = std::filesystem;
namespace io = granlift::io;
using granlift::Kind;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

struct Fixture {
  granlift::Particles p;
  io::LammpsState s;
  fs::path dir;
  Fixture() {
    dir = fs::temp_directory_path() / ("granlift-lmp-" + std::to_string(::getpid()));
    fs::create_directories(dir);
    p.add(Kind::Bed, 0, 0.0025, 2500.0, {0.01, 0.0, 0.0});
    p.add(Kind::Wall, 0, 0.0025, 2500.0, {-0.02, 0.01, 0.05});
    p.add(Kind::Wall, 0, 0.0025, 2500.0, {0.03, -0.01, -0.05});
    p.add(Kind::Intruder, 0, 0.004, 2500.0, {0.0, 0.0, 0.0});
    p.vx[0] = 0.25;
    p.wy[0] = -3.0;
    // Memory order differs from tag order: the files follow the tags.
    p.permute({3, 1, 2, 0});
    s.particles = &p;
    s.box.lo = {-0.05, -0.05, -1};
    s.box.hi = {0.05, 0.05, 1};
    s.time = 1.5;
    s.top_wall_velocity = 0.35;
    s.bottom_wall_velocity = -0.15;
    s.skin = 0.0009765625;  // 2^-10 m: exact in decimal
  }
  ~Fixture() { fs::remove_all(dir); }
};

}  // namespace

TEST(LammpsExport, DataFileHoldsEachParticleByTag) {
  Fixture f;
  io::write_lammps_data((f.dir / "data.lmp").string(), f.s);
  std::istringstream in(slurp(f.dir / "data.lmp"));
  std::string line;
  std::map<int, std::vector<double>> atoms, vels;
  std::string section;
  bool has_counts = false;
  while (std::getline(in, line)) {
    if (line == "4 atoms") has_counts = true;
    if (line == "Atoms" || line == "Velocities") {
      section = line;
      continue;
    }
    std::istringstream l(line);
    std::vector<double> v;
    for (double x; l >> x;) v.push_back(x);
    if (section == "Atoms" && v.size() == 7) atoms[static_cast<int>(v[0])] = v;
    if (section == "Velocities" && v.size() == 7) vels[static_cast<int>(v[0])] = v;
  }
  EXPECT_TRUE(has_counts);
  ASSERT_EQ(atoms.size(), 4u);
  ASSERT_EQ(vels.size(), 4u);
  // id = tag + 1; types 1 bed, 2 top wall, 3 bottom wall, 4 intruder.
  EXPECT_EQ(atoms[1][1], 1);
  EXPECT_EQ(atoms[2][1], 2);
  EXPECT_EQ(atoms[3][1], 3);
  EXPECT_EQ(atoms[4][1], 4);
  EXPECT_DOUBLE_EQ(atoms[1][2], 0.005);
  EXPECT_NEAR(atoms[4][3], 2500.0, 1e-9);
  EXPECT_DOUBLE_EQ(atoms[1][4], 0.01);
  EXPECT_DOUBLE_EQ(vels[1][1], 0.25);
  EXPECT_DOUBLE_EQ(vels[1][5], -3.0);
}

TEST(LammpsExport, ScriptsNameTheContactLawWallsAndController) {
  Fixture f;
  io::write_liggghts_input((f.dir / "in.liggghts").string(), f.s, "data.lmp", "run 7\n");
  io::write_lammps_input((f.dir / "in.lammps").string(), f.s, "data.lmp", "run 7\n");
  const auto lig = slurp(f.dir / "in.liggghts"), lmp = slurp(f.dir / "in.lammps");
  for (const auto* s : {&lig, &lmp}) {
    EXPECT_NE(s->find("read_data data.lmp\n"), std::string::npos);
    EXPECT_NE(s->find("fix mvt walltop move linear 0.34999999999999998 0.0 0.0\n"), std::string::npos) << *s;
    EXPECT_NE(s->find("fix frz frozen freeze\n"), std::string::npos);
    EXPECT_NE(s->find("fix ctl bed addforce v_fxc 0.0 0.0\n"), std::string::npos);
    EXPECT_NE(s->find("neighbor 0.0009765625 bin\n"), std::string::npos);
    EXPECT_EQ(s->substr(s->size() - 6), "run 7\n");
  }
  EXPECT_NE(lig.find("pair_style gran model hertz tangential history\n"), std::string::npos);
  EXPECT_NE(lmp.find("pair_style granular\n"), std::string::npos);
  EXPECT_NE(lmp.find(fmt::format("pair_coeff * * hertz/material 50000000 {:.17g} 0.40000000000000002 "
                                 "tangential mindlin NULL",
                                 io::tsuji_equivalent_restitution(0.8))),
            std::string::npos)
      << lmp;
}

// Tsuji's alpha(e') equals sqrt(5) |beta(e)| (LIGGGHTS' damping): e = 0.8
// gives alpha = 0.158426 at e' = 0.72923 (checked by hand with the
// polynomial); e -> 1 needs no damping, e' -> 1.
TEST(LammpsExport, TsujiRestitutionMatchesTheHertzDamping) {
  EXPECT_NEAR(io::tsuji_equivalent_restitution(0.8), 0.729231, 1e-5);
  EXPECT_GT(io::tsuji_equivalent_restitution(0.99), 0.98);
  EXPECT_LT(io::tsuji_equivalent_restitution(0.5), io::tsuji_equivalent_restitution(0.8));
}

TEST(LammpsDump, DumpCustomLayout) {
  Fixture f;
  io::write_lammps_dump((f.dir / "d.lammpstrj").string(), f.p, f.s.box, 1234);
  const auto t = slurp(f.dir / "d.lammpstrj");
  EXPECT_EQ(t.rfind("ITEM: TIMESTEP\n1234\nITEM: NUMBER OF ATOMS\n4\nITEM: BOX BOUNDS pp pp ff\n", 0), 0u) << t;
  const auto at = t.find("ITEM: ATOMS id type x y z vx vy vz radius fx fy fz\n1 1 0.01 0 0 0.25 0 0 0.0025 0 0 0\n");
  EXPECT_NE(at, std::string::npos) << t;
}
