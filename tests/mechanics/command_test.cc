// The `musculus mechanics` command: outputs, MPI (1 vs 2 processes), a failing run (doc/model.md
// section 7).
#include "approx.h"
#include "io/csv.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

using musculus::testing::approx;
using musculus::testing::program;
using musculus::testing::run_command;

namespace
{
  std::string output_dir(const std::string &name)
  {
    const std::filesystem::path dir = musculus::testing::temporary_path("mechanics-" + name);
    std::filesystem::remove_all(dir);
    return dir.string();
  }

  const std::string block = " -p Mechanics/Mesh=block -p 'Mechanics/Block size=40,10,10'";

  /// Runs `musculus mechanics ARGS --no-plot --output-dir DIR`, expects exit @p status (its output
  /// in @p out, if given) and returns DIR/force_length.csv with its stretch, passive, total and
  /// active columns.
  musculus::io::CsvTable force_length_study(const std::string &args,
                                            const std::string &dir,
                                            const int status   = 0,
                                            std::string *out_p = nullptr)
  {
    std::string out;
    EXPECT_EQ(run_command(program() + " mechanics" + args + " --no-plot --output-dir " + dir, &out),
              status)
      << out;
    if (out_p)
      *out_p = out;
    return musculus::io::read_csv(
      dir + "/force_length.csv", {"stretch", "passive_force_N", "total_force_N", "active_force_N"});
  }
} // namespace

// If this fails, the command's outputs (force.csv columns, the ParaView series) or its force are
// wrong: an isometric straight block at full activation pulls with sigma_ten f_active(1) area =
// 0.25 * 100 N (the default sigma_ten^ff).
TEST(MechanicsCommand, WritesForceAndParaViewSeries)
{
  const std::string dir = output_dir("block");
  std::string out;
  const int status =
    run_command(program() + " mechanics" + block + " -p 'Mechanics/Block elements=2,1,1'" +
                  " -p 'Mechanics/End time=2' --output-dir " + dir,
                &out);
  ASSERT_EQ(status, 0) << out;
  const auto table = musculus::io::read_csv(dir + "/force.csv", {"t_ms", "force_N", "force_2_N"});
  EXPECT_EQ(table.columns[0], "t_ms");
  EXPECT_EQ(table.columns[1], "force_N");
  EXPECT_EQ(table.columns[2], "force_above_rest_N");
  ASSERT_EQ(table.rows.size(), 3u);
  for (const auto &row : table.rows)
    {
      EXPECT_TRUE(approx(row[1], 25.0, 0, 1e-8));
      EXPECT_TRUE(approx(row[table.column("force_2_N")], 25.0, 0, 1e-8));
      // Isometric at rest the force is zero, so all of it is above rest.
      EXPECT_TRUE(approx(row[2], 25.0, 0, 1e-8));
    }
  EXPECT_TRUE(std::filesystem::exists(dir + "/mechanics.pvd"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/mechanics_0002.pvtu"));
}

// If this fails, force_above_rest_N is not the force minus the resting (alpha = 0) force under the
// same boundary conditions (doc/model.md section 8): here the passive force of a 5 % stretch.
TEST(MechanicsCommand, ForceAboveRestSubtractsThePassiveForce)
{
  const std::string dir   = output_dir("rest");
  const std::string table = dir + "_alpha.csv";
  {
    std::ofstream f(table);
    f << "t_ms,alpha\n0,0\n1,1\n";
  }
  std::string out;
  ASSERT_EQ(run_command(program() + " mechanics" + block + " -p 'Mechanics/Block elements=2,1,1'" +
                          " -p 'Mechanics/Prescribed displacement=2'" +
                          " -p 'Mechanics/Activation table=" + table +
                          "' -p 'Mechanics/End time=1' --output-dir " + dir,
                        &out),
            0)
    << out;
  const auto rows = musculus::io::read_csv(dir + "/force.csv", {"force_N", "force_above_rest_N"});
  ASSERT_EQ(rows.rows.size(), 2u);
  const std::size_t force = rows.column("force_N"), above = rows.column("force_above_rest_N");
  const double passive = rows.rows[0][force];
  std::printf(
    "passive force at 5 %% stretch %.6g N; active at alpha = 1: %.6g N, above rest %.6g N\n",
    passive,
    rows.rows[1][force],
    rows.rows[1][above]);
  EXPECT_GT(passive, 0.05); // matrix and f_passive(1.05) over 100 mm^2: 0.11 N
  EXPECT_TRUE(approx(rows.rows[0][above], 0.0, 1e-9 * passive));
  // force.csv holds 10 significant digits.
  EXPECT_TRUE(approx(rows.rows[1][above], rows.rows[1][force] - passive, 0, 1e-8));
  EXPECT_GT(rows.rows[1][above], 1.0);
}

/*
 * The force-length study on the straight block held at its end faces: at the rest length the
 * isometric block is homogeneous (u = 0), so the active force after the activation time is exactly
 * sigma_ten f_active(1) area = 25 N and the passive force 0; stretched by 5 % the passive force is
 * positive and the total exceeds it. If this fails, the study's rows, the activation ramp or the
 * fresh solver it starts from are wrong.
 */
TEST(MechanicsCommand, ForceLengthStudyWritesPassiveAndActiveForce)
{
  const auto table = force_length_study(block + " -p 'Mechanics/Block elements=2,1,1'" +
                                          " -p 'Mechanics/Force-length stretches=1,1.05'" +
                                          " -p 'Mechanics/Force-length activation time=8'",
                                        output_dir("force-length"));
  ASSERT_EQ(table.rows.size(), 2u);
  const std::size_t passive = table.column("passive_force_N"),
                    total   = table.column("total_force_N");
  EXPECT_TRUE(approx(table.rows[0][passive], 0.0, 1e-9));
  EXPECT_TRUE(approx(table.rows[0][total], 25.0, 0, 1e-8));
  EXPECT_GT(table.rows[1][passive], 0.05);
  EXPECT_GT(table.rows[1][total], table.rows[1][passive] + 1.0);
}

/*
 * A length whose solve fails (the block compressed to 0.3 of its length, activated) must not lose
 * the others: its row holds NaN, the lengths after it are still solved, each from the reference
 * state (1.05 gives the same row as in a study of 1.05 alone), and the command exits 1 naming the
 * stretch. If this fails, the study stops at the first failure, carries one length's state into the
 * next, or reports success.
 */
TEST(MechanicsCommand, ForceLengthStudyKeepsTheLengthsThatConverge)
{
  const std::string args =
    block + " -p 'Mechanics/Block elements=2,1,1' -p 'Mechanics/Force-length activation time=8'";
  std::string out;
  const auto table = force_length_study(args + " -p 'Mechanics/Force-length stretches=1,0.3,1.05'",
                                        output_dir("force-length-failure"),
                                        1,
                                        &out);
  EXPECT_NE(out.find("did not converge at 1 stretch(es)"), std::string::npos) << out;
  EXPECT_NE(out.find("stretch 0.3:"), std::string::npos) << out;
  const auto one = force_length_study(args + " -p 'Mechanics/Force-length stretches=1.05'",
                                      output_dir("force-length-1.05"));
  ASSERT_EQ(table.rows.size(), 3u);
  ASSERT_EQ(one.rows.size(), 1u);
  const std::size_t total = table.column("total_force_N");
  EXPECT_TRUE(approx(table.rows[0][total], 25.0, 0, 1e-8));
  EXPECT_TRUE(std::isnan(table.rows[1][total]));
  EXPECT_EQ(table.rows[2], one.rows[0]);
}

/*
 * The Visible Human TA with the rigid insertion (scenarios/ta-force-length.prm, three of its
 * lengths): the active force has a muscle's shape, rising from 0.97 to 0.99 of the rest length and
 * falling beyond it (1.03), and the passive force rises with length from a push below the rest
 * length to a pull above it. The values are those of doc/mechanics.md to 1 %. If this fails, the
 * insertion, the aponeurosis that moves with it, the study's activation or the force-length
 * relation of the fibres on the real architecture is wrong.
 */
TEST(MechanicsCommand, TaForceLengthHasAMusclesShape)
{
  const auto table =
    force_length_study(" " + std::string(MUSCULUS_SOURCE_DIR) + "/scenarios/ta-force-length.prm" +
                         " -p 'Mechanics/Force-length stretches=0.97,0.99,1.03'",
                       output_dir("ta-force-length"));
  ASSERT_EQ(table.rows.size(), 3u);
  const std::size_t passive = table.column("passive_force_N"),
                    active  = table.column("active_force_N");
  std::printf("TA force-length (rigid insertion): active %.1f, %.1f, %.1f N; passive %.2f, %.2f, "
              "%.2f N at 0.97, 0.99, 1.03\n",
              table.rows[0][active],
              table.rows[1][active],
              table.rows[2][active],
              table.rows[0][passive],
              table.rows[1][passive],
              table.rows[2][passive]);
  EXPECT_LT(table.rows[0][active], 0.9 * table.rows[1][active]);
  EXPECT_LT(table.rows[2][active], 0.7 * table.rows[1][active]);
  EXPECT_LT(table.rows[0][passive], table.rows[1][passive]);
  EXPECT_LT(table.rows[1][passive], 0.0);
  EXPECT_GT(table.rows[2][passive], 0.0);
  EXPECT_TRUE(approx(table.rows[1][active], 882.3, 0, 0.01));
}

// If this fails, the distributed solve (mesh partition, ghost values, MUMPS, reaction sums over
// processes) gives a different force on 2 processes than on 1.
TEST(MechanicsCommand, TwoProcessesGiveTheSameForce)
{
  ::setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
  ::setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
  const std::string args =
    " mechanics" + block + " -p 'Mechanics/Block elements=4,1,1'" +
    " -p 'Mechanics/Block bulge=0.3' -p 'Mechanics/Global refinements=1'" +
    " -p 'Mechanics/Prescribed displacement=2' -p Mechanics/Activation=0.3 --output-dir ";
  const std::string dir1 = output_dir("np1"), dir2 = output_dir("np2");
  std::string out;
  ASSERT_EQ(run_command(program() + args + dir1, &out), 0) << out;
  ASSERT_EQ(run_command("mpirun --oversubscribe -np 2 " + program() + args + dir2, &out), 0) << out;
  const auto one = musculus::io::read_csv(dir1 + "/force.csv");
  const auto two = musculus::io::read_csv(dir2 + "/force.csv");
  ASSERT_EQ(one.rows.size(), two.rows.size());
  for (std::size_t c = 1; c <= 10; ++c)
    EXPECT_TRUE(approx(two.rows[0][c], one.rows[0][c], 1e-9 * std::abs(one.rows[0][1]), 1e-8))
      << one.columns[c] << " differs: 1 process " << one.rows[0][c] << ", 2 processes "
      << two.rows[0][c];
  std::printf("force 1 process %.12g N, 2 processes %.12g N, difference %.3g N\n",
              one.rows[0][1],
              two.rows[0][1],
              two.rows[0][1] - one.rows[0][1]);
}

// If this fails, a solve that does not converge either passes silently or loses the rows already
// written.
TEST(MechanicsCommand, FailingSolveStopsClearlyAndKeepsOutput)
{
  const std::string dir   = output_dir("fail");
  const std::string table = dir + "_alpha.csv";
  {
    std::ofstream f(table);
    f << "t_ms,alpha\n0,0\n1,1\n";
  }
  std::string out;
  const int status =
    run_command(program() + " mechanics" + block + " -p 'Mechanics/Block bulge=0.3'" +
                  " -p 'Mechanics/Activation table=" + table + "' -p 'Mechanics/End time=1'" +
                  " -p 'Mechanics/Max Newton iterations=1' -p 'Mechanics/Max step halvings=0'" +
                  " --output-dir " + dir,
                &out);
  EXPECT_EQ(status, 1) << out;
  EXPECT_NE(out.find("did not converge"), std::string::npos) << out;
  EXPECT_NE(out.find("residual history"), std::string::npos) << out;
  const auto rows = musculus::io::read_csv(dir + "/force.csv");
  EXPECT_EQ(rows.rows.size(), 1u) << "the converged step t = 0 must be kept";
}

// If this fails, a wrong material constant in the parameter file is not reported clearly.
TEST(MechanicsCommand, RejectsNonPositiveConstant)
{
  std::string out;
  EXPECT_EQ(run_command(program() + " mechanics" + block + " -p Mechanics/c2=0 --output-dir " +
                          output_dir("bad"),
                        &out),
            1);
  EXPECT_NE(out.find("Mechanics/c2"), std::string::npos) << out;
}
