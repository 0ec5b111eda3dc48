// Tests the DYNALIST II deck reader: the manual's sample decks, every NAMELIST form they use
// (X=v, X(i)=list, X(i,j)=list by columns, empty items, ISYMx mirroring, literals, $ and $END,
// stacked cases, IFOUT persistence) and the errors, each naming file, line and variable.
#include "app/dynalist_deck.h"

#include <gtest/gtest.h>

#include <fstream>
#include <initializer_list>
#include <sstream>
#include <string>
#include <vector>

#include "support/input_error.h"

namespace kytoon::app::dynalist {
namespace {

constexpr const char* kFile = "test.deck";

std::vector<Case> read(const std::string& text) { return read_deck(text, kFile); }

std::string scenario_text(const std::string& name) {
  const std::string path = std::string(KYTOON_SOURCE_DIR) + "/scenarios/" + name;
  std::ifstream in(path, std::ios::binary);
  EXPECT_TRUE(in) << path;
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<Case> read_scenario(const std::string& name) {
  return read_deck(scenario_text(name), name);
}

// A case of the given steps, closed by $START NTYPE=5.
std::string one_case(const std::string& steps) {
  return " TEST CASE\n" + steps + " $START NTYPE=5,$\n";
}

// A $COMPO step with the given items.
std::string compo(const std::string& items) {
  return " $START NTYPE=1,$\n $COMPO\n " + items + "\n $END\n";
}

// A $SHAKE step: the required items, then `items`.
std::string shake(const std::string& items) {
  return " $START NTYPE=4,$\n $SHAKE NAXLE=1,LAXLE(1)=1,NLOOK=1,LOOK(1)=1,\n"
         " OMIN=.1,OMAX=10,NSTEP=10,\n " + items + "\n $END\n";
}

const Compo& compo_of(const Case& c, std::size_t step) {
  return std::get<Compo>(c.steps.at(step).group);
}

Compo read_compo(const std::string& items) {
  const auto cases = read(one_case(compo(items)));
  return compo_of(cases.at(0), 0);
}

Shake read_shake(const std::string& items) {
  const auto cases = read(one_case(shake(items)));
  return std::get<Shake>(cases.at(0).steps.at(0).group);
}

// Reading `text` throws InputError at `line` with `key`, and the message names the file and
// contains every one of `parts`.
void expect_error(const std::string& text, int line, const std::string& key,
                  std::initializer_list<std::string> parts) {
  testing::expect_input_error([&] { read(text); }, kFile, line, key, parts);
}

std::vector<int> ntypes(const Case& c) {
  std::vector<int> out;
  for (const auto& s : c.steps) out.push_back(s.ntype);
  return out;
}

// --- The shipped decks ----------------------------------------------------------------------

TEST(DynalistDeck, SampleTwoAppendixA) {
  const auto cases = read_scenario("dynalist-sample-2.deck");
  ASSERT_EQ(cases.size(), 1u);
  const Case& c = cases[0];
  EXPECT_EQ(c.title, "RIGID CAR WITH TWO TRUCKS LATERAL RESPONSE V=450 FT/SEC");
  EXPECT_EQ(c.line, 1);
  EXPECT_EQ(ntypes(c), (std::vector<int>{1, 1, 3, 4, 5}));
  for (const auto& s : c.steps) EXPECT_EQ(s.ifout, 0);
  EXPECT_EQ(c.steps[0].newtap, 0);
  EXPECT_EQ(c.steps[1].newtap, 1);
  EXPECT_EQ(c.steps[2].iresp, 1);

  const Compo& truck = compo_of(c, 0);
  EXPECT_EQ(truck.comnam, 1.0);
  EXPECT_EQ(truck.igen, 0);
  EXPECT_EQ(truck.nu, 8);
  EXPECT_EQ(truck.ncon, 2);
  EXPECT_EQ(truck.nrigs, 0);
  EXPECT_EQ(truck.nfree, 6);
  ASSERT_EQ(truck.stiff.rows(), 8);
  ASSERT_EQ(truck.stiff.cols(), 8);
  // Not symmetric: the wheelset's creep couples yaw to lateral (2 f a lambda / r0) and lateral
  // to yaw (-2 f) differently.
  EXPECT_EQ(truck.stiff(3, 2), 2.8125E5);  // STIFF(4,3)
  EXPECT_EQ(truck.stiff(2, 3), -6E6);      // STIFF(3,4)
  EXPECT_EQ(truck.stiff(7, 6), 2.8125E5);  // STIFF(8,7)
  EXPECT_EQ(truck.stiff(5, 5), 8.1E7);     // STIFF(6,6)
  EXPECT_EQ(truck.stiff(4, 0), -1.75E4);   // STIFF(5,1): given in column 1
  EXPECT_EQ(truck.stiff(0, 4), -1.75E4);   // STIFF(1,5): given in column 5
  // ISYMC=1 mirrors DAMP(1,5) to DAMP(5,1).
  EXPECT_EQ(truck.damp(0, 4), -1.55E3);
  EXPECT_EQ(truck.damp(4, 0), -1.55E3);
  EXPECT_EQ(truck.damp(2, 2), 1.333333333333E4);
  EXPECT_TRUE(truck.damp.isApprox(truck.damp.transpose(), 0.0));
  EXPECT_EQ(truck.amass(5, 5), 2800);
  EXPECT_EQ(truck.amass(0, 0), 0);  // constraint coordinates carry no mass
  EXPECT_TRUE(truck.phi == Eigen::MatrixXd::Identity(8, 8));

  const Compo& car = compo_of(c, 1);
  EXPECT_EQ(car.comnam, 2.0);
  EXPECT_EQ(car.nrigs, 2);
  ASSERT_EQ(car.amass.rows(), 2);
  EXPECT_EQ(car.amass(1, 1), 1.85E6);
  EXPECT_TRUE(car.stiff.isZero(0.0));

  const Syn& syn = std::get<Syn>(c.steps[2].group);
  EXPECT_EQ(syn.ncomp, 3);
  EXPECT_EQ(syn.prenam, (std::vector<double>{1, 2, 1}));
  EXPECT_EQ(syn.nrowg, 4);
  EXPECT_EQ(syn.kdep, (std::vector<int>{1, 2, 11, 12}));
  ASSERT_EQ(syn.g.rows(), 4);
  EXPECT_EQ(syn.g.cols(), 12);  // the highest column given
  EXPECT_EQ(syn.g(0, 9), -41.5);   // G(1,10)
  EXPECT_EQ(syn.g(2, 9), 41.5);    // G(3,10)
  EXPECT_EQ(syn.g(3, 11), 1);      // G(4,12)
  EXPECT_EQ(syn.g(0, 1), 0);

  const Shake& sh = std::get<Shake>(c.steps[3].group);
  EXPECT_EQ(sh.naxle, 4);
  EXPECT_EQ(sh.laxle, (std::vector<int>{4, 8, 14, 18}));
  EXPECT_EQ(sh.nlook, 3);
  EXPECT_EQ(sh.look, (std::vector<int>{11, 15, 17}));
  EXPECT_EQ(sh.forc0, (std::vector<double>(4, 2.8125E5)));
  EXPECT_EQ(sh.forc1, (std::vector<double>(4, 0.0)));
  EXPECT_EQ(sh.phase, (std::vector<double>{0, .0177777777, .1844444444, .202222222}));
  EXPECT_EQ(sh.omin, .01);
  EXPECT_EQ(sh.omax, 100);
  EXPECT_EQ(sh.nstep, 200);
  EXPECT_EQ(sh.kind, 2);  // the default
  EXPECT_EQ(sh.npsd, 3);
  EXPECT_EQ(sh.psd, (std::vector<double>{9E-3, 9E-3, 9E-9}));
  EXPECT_EQ(sh.cycls, (std::vector<double>{.01, .1, 100}));
  EXPECT_EQ(sh.iplot, 1);
  EXPECT_EQ(sh.nplot, (std::vector<int>{1, 1, 1}));
  EXPECT_EQ(sh.size, 8);
  EXPECT_EQ(sh.more, 0);
  EXPECT_TRUE(std::holds_alternative<std::monostate>(c.steps[4].group));
}

TEST(DynalistDeck, AppendixAsPrintedNamesTheForcoSlip) {
  // Appendix A prints FORCO for FORC0 (line 44 of the file); everything before it reads.
  testing::expect_input_error([] { read_scenario("dynalist-sample-2-appendix.deck"); },
                              "dynalist-sample-2-appendix.deck", 44, "FORCO",
                              {"did you mean FORC0?"});
  // And the corrected deck differs from it in that name only.
  std::string printed = scenario_text("dynalist-sample-2-appendix.deck");
  const std::size_t at = printed.find("FORCO(1)");
  ASSERT_NE(at, std::string::npos);
  printed.replace(at, 8, "FORC0(1)");
  EXPECT_EQ(printed, scenario_text("dynalist-sample-2.deck"));
}

TEST(DynalistDeck, SampleOneVerticalTrain) {
  const auto cases = read_scenario("dynalist-sample-1.deck");
  ASSERT_EQ(cases.size(), 1u);
  const Case& c = cases[0];
  EXPECT_EQ(c.title, "VERTICAL RESPONSE FOR A TRAIN V=450 FT/SEC");
  EXPECT_EQ(ntypes(c), (std::vector<int>{1, 1, 3, 4, 5}));
  EXPECT_EQ(c.steps[0].newtap, 0);  // NEWTAP=, leaves the default
  EXPECT_EQ(c.steps[0].ifout, 0);   // IFOUT=, too

  const Compo& car = compo_of(c, 0);
  ASSERT_EQ(car.amass.rows(), 6);
  EXPECT_EQ(car.phi.rows(), 6);
  EXPECT_EQ(car.amass(1, 1), 2800);
  EXPECT_EQ(car.stiff(5, 5), 1.005E7);
  EXPECT_EQ(car.stiff(4, 5), 0);
  // ISYMK=1 and ISYMC=1 mirror the upper triangle given column by column.
  EXPECT_EQ(car.stiff(3, 1), -4.5E5);  // from STIFF(2,4), second value of STIFF(1,4)=...
  EXPECT_EQ(car.stiff(5, 3), -4.5E5);  // from STIFF(4,6)
  EXPECT_EQ(car.stiff(4, 3), 7.719E5);
  EXPECT_EQ(car.damp(2, 0), -3E3);
  EXPECT_EQ(car.damp(3, 3), 9.8415E6);
  EXPECT_TRUE(car.stiff.isApprox(car.stiff.transpose(), 0.0));
  EXPECT_TRUE(car.damp.isApprox(car.damp.transpose(), 0.0));
  EXPECT_TRUE(car.amass.isDiagonal(0.0));
  EXPECT_EQ(car.phi(2, 3), 50);
  EXPECT_EQ(car.phi(3, 3), -50);
  EXPECT_EQ(car.phi(1, 1), -4);

  const Compo& link = compo_of(c, 1);
  EXPECT_EQ(link.ncon, 4);
  ASSERT_EQ(link.stiff.rows(), 4);
  EXPECT_EQ(link.stiff(3, 1), -1.25E6);
  EXPECT_EQ(link.stiff(3, 3), 1.25E6);

  const Syn& syn = std::get<Syn>(c.steps[2].group);
  EXPECT_EQ(syn.nrowg, 8);
  EXPECT_EQ(syn.kdep, (std::vector<int>{7, 8, 9, 10, 17, 18, 19, 20}));
  EXPECT_EQ(syn.g.cols(), 24);
  EXPECT_EQ(syn.g(2, 7), -1);   // G(3,8)
  EXPECT_EQ(syn.g(3, 9), -1);   // G(4,10)
  EXPECT_EQ(syn.g(3, 12), .1);  // G(4,13)

  const Shake& sh = std::get<Shake>(c.steps[3].group);
  EXPECT_EQ(sh.naxle, 12);
  EXPECT_EQ(sh.forc0, (std::vector<double>(12, 3E5)));
  EXPECT_EQ(sh.forc1, (std::vector<double>(12, 2.1E4)));
  EXPECT_EQ(sh.phase[0], 0);  // the empty first item
  EXPECT_EQ(sh.phase[1], .017777);
  EXPECT_EQ(sh.phase[11], .646666);
  EXPECT_EQ(sh.isin, 1);
  EXPECT_EQ(sh.hite, .0416666);
  EXPECT_EQ(sh.hertz, 5.2941);
  EXPECT_EQ(sh.nstep, 20);
  EXPECT_EQ(sh.npsd, 0);
  EXPECT_EQ(sh.nplot, (std::vector<int>(4, 0)));
  EXPECT_EQ(sh.size, 11);
}

TEST(DynalistDeck, SampleThreeGeneratedCarTrain) {
  const auto cases = read_scenario("dynalist-sample-3.deck");
  ASSERT_EQ(cases.size(), 1u);
  const Case& c = cases[0];
  EXPECT_EQ(c.title, "GENERATE RESPONSE FOR A 3-CAR TRAIN AT 450 FT/SEC");
  EXPECT_EQ(ntypes(c), (std::vector<int>{1, 1, 2, 3, 4, 5}));
  EXPECT_EQ(c.steps[3].iresp, 2);
  EXPECT_EQ(c.steps[4].iresp, 0);  // not kept from the previous $START

  const Compo& car = compo_of(c, 0);
  EXPECT_EQ(car.igen, 1);
  EXPECT_EQ(car.nu, 14);
  EXPECT_EQ(car.nfree, 14);
  EXPECT_EQ(car.ncon, 0);
  EXPECT_EQ(car.amass.size(), 0);  // the generator makes the matrices
  EXPECT_EQ(car.rail.velo, 450);
  EXPECT_EQ(car.rail.creep, 3E6);
  EXPECT_EQ(car.rail.rad, 1.333333);
  EXPECT_EQ(car.rail.cone, .025);
  EXPECT_EQ(car.rail.gage, 5);
  EXPECT_EQ(car.rail.cwb, 83);
  EXPECT_EQ(car.rail.amw, 60);
  EXPECT_EQ(car.rail.amt, 250);
  EXPECT_EQ(car.rail.ait, 2800);
  EXPECT_EQ(car.rail.dlw, 0);
  EXPECT_EQ(car.rail.dyt, 1);
  EXPECT_EQ(car.rail.syw, 3E7);
  EXPECT_EQ(car.rail.asymm, 0);  // given; the default is 0.0025

  const Editt& e = std::get<Editt>(c.steps[2].group);
  EXPECT_EQ(e.nmode2, (std::vector<int>{12, 0}));
  ASSERT_EQ(e.modes.size(), 2u);
  EXPECT_EQ(e.modes[0], (std::vector<int>{9, 10, 11, 12, 21, 22, 23, 24, 25, 26, 27, 28}));
  EXPECT_TRUE(e.modes[1].empty());
  EXPECT_EQ(e.nmode2_lines, (std::vector<int>{21, 21}));

  const Syn& syn = std::get<Syn>(c.steps[3].group);
  EXPECT_EQ(syn.kdep, (std::vector<int>{15, 16, 17, 18, 33, 34, 35, 36}));
  EXPECT_EQ(syn.g.cols(), 44);
  EXPECT_EQ(syn.g(0, 7), -50);  // G(1,8)
  EXPECT_EQ(syn.g(3, 25), 1);   // G(4,26)
  EXPECT_EQ(syn.g(7, 35), -1);  // G(8,36)

  const Shake& sh = std::get<Shake>(c.steps[4].group);
  EXPECT_EQ(sh.igen, 1);
  EXPECT_EQ(sh.kind, 0);
  EXPECT_EQ(sh.forc0, (std::vector<double>(12, 0.0)));
  EXPECT_EQ(sh.laxle.back(), 50);
  EXPECT_EQ(sh.phase[9], .462222);
  EXPECT_EQ(sh.cycls.back(), 100);
  EXPECT_EQ(sh.nplot, (std::vector<int>{1, 1, 1, 1}));
}

TEST(DynalistDeck, SampleFourResponseFromTheModalFile) {
  const auto cases = read_scenario("dynalist-sample-4.deck");
  ASSERT_EQ(cases.size(), 1u);
  const Case& c = cases[0];
  EXPECT_EQ(c.title, "ACCELERATION RESPONSE FOR THREE-CAR TRAIN AT 450 FT/SEC");
  EXPECT_EQ(ntypes(c), (std::vector<int>{4, 5}));
  EXPECT_EQ(c.steps[0].iresp, 2);
  const Shake& sh = std::get<Shake>(c.steps[0].group);
  EXPECT_EQ(sh.kind, 2);
  EXPECT_EQ(sh.forc0, (std::vector<double>(12, 2.8125E5)));
  EXPECT_EQ(sh.phase[1], .017777);
  EXPECT_EQ(sh.look, (std::vector<int>{15, 33, 43, 45}));
  EXPECT_EQ(sh.nplot, (std::vector<int>{1, 1, 1, 0}));
  EXPECT_EQ(sh.iplot, 1);
  EXPECT_EQ(sh.size, 11);
}

// --- The NAMELIST forms ----------------------------------------------------------------------

TEST(DynalistDeck, MatrixListsFillColumnByColumnAndWrap) {
  // n = 3: AMASS(2,1)=a,b,c,d sets (2,1), (3,1), then (1,2), (2,2) at the top of column 2.
  const Compo c = read_compo("NU=3,NFREE=3,AMASS(2,1)=1,2,3,4, PHI=7,8,9");
  EXPECT_EQ(c.amass(1, 0), 1);
  EXPECT_EQ(c.amass(2, 0), 2);
  EXPECT_EQ(c.amass(0, 1), 3);
  EXPECT_EQ(c.amass(1, 1), 4);
  EXPECT_EQ(c.amass(0, 0), 0);
  // A matrix without indices fills from (1,1).
  EXPECT_EQ(c.phi(0, 0), 7);
  EXPECT_EQ(c.phi(2, 0), 9);
  // PHI is NU x n.
  const Compo d = read_compo("NU=2,NCON=1,NFREE=2,PHI(2,3)=5");
  EXPECT_EQ(d.phi.rows(), 2);
  EXPECT_EQ(d.phi.cols(), 3);
  EXPECT_EQ(d.phi(1, 2), 5);
}

TEST(DynalistDeck, EmptyItemsLeaveTheirElement) {
  const Compo c = read_compo("NU=1,NFREE=3,STIFF(1,1)=1,2,3, STIFF(1,1)=,,30");
  EXPECT_EQ(c.stiff(0, 0), 1);
  EXPECT_EQ(c.stiff(1, 0), 2);
  EXPECT_EQ(c.stiff(2, 0), 30);
  const Shake s = read_shake("PHASE(1)=, NPLOT(1)=,");
  EXPECT_EQ(s.phase, (std::vector<double>{0}));
  const auto cases =
      read(" T\n $START NTYPE=1, NEWTAP=, IRESP=2, IRESP=,\n $END\n"
           " $COMPO NU=1,NFREE=1 $END\n $START NTYPE=5 $END\n");
  EXPECT_EQ(cases[0].steps[0].newtap, 0);
  EXPECT_EQ(cases[0].steps[0].iresp, 2);
}

TEST(DynalistDeck, SymmetryFlagsMirrorTheUpperTriangle) {
  const Compo c = read_compo("NU=3,NFREE=3,ISYMM=1,ISYMK=1,AMASS(1,2)=5,STIFF(1,3)=1,2,3,"
                             "DAMP(1,2)=4,DAMP(2,1)=6");
  EXPECT_EQ(c.amass(1, 0), 5);
  EXPECT_EQ(c.stiff(2, 0), 1);
  EXPECT_EQ(c.stiff(2, 1), 2);
  EXPECT_EQ(c.stiff(2, 2), 3);
  // ISYMC=0: DAMP as given.
  EXPECT_EQ(c.damp(0, 1), 4);
  EXPECT_EQ(c.damp(1, 0), 6);
  expect_error(one_case(compo("NU=2,NFREE=2,ISYMK=1,STIFF(1,1)=1,2")), 4, "STIFF",
               {"STIFF(2,1) is below the diagonal", "ISYMK=1", "STIFF(1,2)"});
}

TEST(DynalistDeck, FortranLiterals) {
  const Compo c = read_compo("NU=1,NFREE=8,AMASS(1,1)=1.D0,.5,2.8125E5,-3E3,0.1E+01,+2,1.,-.25D-1");
  const std::vector<double> want{1, .5, 2.8125E5, -3E3, 1, 2, 1, -.025};
  for (std::size_t k = 0; k < want.size(); ++k)
    EXPECT_EQ(c.amass(static_cast<Eigen::Index>(k), 0), want[k]) << k;
  EXPECT_EQ(read_compo("NU=+2,NFREE=2").nu, 2);
}

TEST(DynalistDeck, NamesInAnyOrderAndAnyCase) {
  // The matrix comes before the counts that size it; lower case as well as upper.
  const Compo c = read_compo("stiff(2,2)=4, nfree=2, Nu=2, ISYMK=1, STIFF(1,2)=3");
  EXPECT_EQ(c.stiff(1, 1), 4);
  EXPECT_EQ(c.stiff(1, 0), 3);
  EXPECT_EQ(c.nu, 2);
}

TEST(DynalistDeck, LaterValueWins) {
  const Compo c = read_compo("NU=1,NFREE=1,COMNAM=1.5,COMNAM=3.25,AMASS(1,1)=1,AMASS(1,1)=2");
  EXPECT_EQ(c.comnam, 3.25);
  EXPECT_EQ(c.amass(0, 0), 2);
}

TEST(DynalistDeck, GroupFormsAndTerminators) {
  const std::string text =
      "   TITLE WITH LEADING BLANKS   \n"
      "\n"
      "$START NTYPE=1,IFOUT=1,$\n"
      "   \n"
      " &COMPO NU=1,NFREE=1,AMASS(1,1)=2 &END\n"
      " $START NTYPE=1 /\n"
      " $COMPO\n"
      "\n"
      "   NU=1,\n"
      "   NFREE=1,\n"
      " $END\n"
      "\n"
      " &START NTYPE=5 /\n";
  const auto cases = read(text);
  ASSERT_EQ(cases.size(), 1u);
  EXPECT_EQ(cases[0].title, "TITLE WITH LEADING BLANKS");
  EXPECT_EQ(ntypes(cases[0]), (std::vector<int>{1, 1, 5}));
  EXPECT_EQ(cases[0].steps[0].line, 3);
  EXPECT_EQ(compo_of(cases[0], 0).line, 5);
  EXPECT_EQ(compo_of(cases[0], 1).line, 7);
  EXPECT_EQ(cases[0].steps[2].line, 13);
  EXPECT_EQ(compo_of(cases[0], 0).amass(0, 0), 2);
}

TEST(DynalistDeck, StackedCasesKeepIfout) {
  const std::string text =
      " FIRST CASE\n"
      " $START NTYPE=1,IFOUT=3,NEWTAP=1,IRESP=2 $END\n"
      " $COMPO NU=1,NFREE=1 $END\n"
      " $START NTYPE=1 $END\n"
      " $COMPO NU=1,NFREE=1 $END\n"
      " $START NTYPE=5 $END\n"
      " SECOND CASE\n"
      " $START NTYPE=1 $END\n"
      " $COMPO NU=1,NFREE=1 $END\n"
      " $START NTYPE=1,IFOUT=0 $END\n"
      " $COMPO NU=1,NFREE=1 $END\n"
      " $START NTYPE=5 $END\n";
  const auto cases = read(text);
  ASSERT_EQ(cases.size(), 2u);
  EXPECT_EQ(cases[1].title, "SECOND CASE");
  EXPECT_EQ(cases[1].line, 7);
  const std::vector<int> ifout{cases[0].steps[0].ifout, cases[0].steps[1].ifout,
                               cases[0].steps[2].ifout, cases[1].steps[0].ifout,
                               cases[1].steps[1].ifout, cases[1].steps[2].ifout};
  EXPECT_EQ(ifout, (std::vector<int>{3, 3, 3, 3, 0, 0}));
  // NEWTAP and IRESP start from 0 at each $START.
  EXPECT_EQ(cases[0].steps[0].newtap, 1);
  EXPECT_EQ(cases[0].steps[0].iresp, 2);
  EXPECT_EQ(cases[0].steps[1].newtap, 0);
  EXPECT_EQ(cases[0].steps[1].iresp, 0);
}

TEST(DynalistDeck, EachGroupStartsFromItsDefaults) {
  const auto cases = read(one_case(compo("NU=1,NFREE=1,ASYMM=0,VELO=10") +
                                   compo("NU=1,NFREE=1") + shake("KIND=0,SIZE=3") +
                                   shake("")));
  const Case& c = cases[0];
  EXPECT_EQ(compo_of(c, 0).rail.asymm, 0);
  EXPECT_EQ(compo_of(c, 1).rail.asymm, 0.0025);
  EXPECT_EQ(compo_of(c, 1).rail.velo, 0);
  EXPECT_EQ(std::get<Shake>(c.steps[3].group).kind, 2);
  EXPECT_EQ(std::get<Shake>(c.steps[3].group).size, 11);
}

TEST(DynalistDeck, EdittModesByComponent) {
  const auto cases = read(one_case(
      " $START NTYPE=2 $END\n $EDITT NMODE2=6,0,4,\n MODES(1,1)=7,8,9,10,11,12,\n"
      " MODES(1,3)=3,4, MODES(3,3)=5,6,\n $END\n"));
  const Editt& e = std::get<Editt>(cases[0].steps[0].group);
  EXPECT_EQ(e.line, 3);
  EXPECT_EQ(e.nmode2, (std::vector<int>{6, 0, 4}));
  EXPECT_EQ(e.modes[0], (std::vector<int>{7, 8, 9, 10, 11, 12}));
  EXPECT_TRUE(e.modes[1].empty());
  EXPECT_EQ(e.modes[2], (std::vector<int>{3, 4, 5, 6}));
}

TEST(DynalistDeck, GeneratedComponentsTakeTheirSizes) {
  const Compo truck = read_compo("IGEN=2,VELO=450");
  EXPECT_EQ(truck.nu, 6);
  EXPECT_EQ(truck.nfree, 6);
  EXPECT_EQ(truck.phi.size(), 0);
  const Compo car = read_compo("IGEN=1,NU=14");  // the generated size may be given
  EXPECT_EQ(car.nu, 14);
}

TEST(DynalistDeck, ShakeModesAndSineInput) {
  const Shake s = read_shake("MORE=3,MODES(1)=4,5,6,ISIN=1,HITE=.04,HERTZ=5,FORC2(1)=1.5");
  EXPECT_EQ(s.modes, (std::vector<int>{4, 5, 6}));
  EXPECT_EQ(s.isin, 1);
  EXPECT_EQ(s.forc2, (std::vector<double>{1.5}));
}

// --- Errors ------------------------------------------------------------------------------------

TEST(DynalistDeck, UnknownNamesSuggestTheNearestOfTheGroup) {
  struct Slip {
    std::string deck;
    int line;
    std::string name, suggestion;
  };
  const std::vector<Slip> slips = {
      {one_case(compo("CONNAM=1,NU=1,NFREE=1")), 4, "CONNAM", "COMNAM"},
      {one_case(compo("IGEN=1,RAO=1.33")), 4, "RAO", "RAD"},
      {one_case(compo("IGEN=1,CWR=83")), 4, "CWR", "CWB"},
      {one_case(compo("IGEN=1,OYT=1")), 4, "OYT", "DYT"},
      {one_case(compo("IGEN=1,SYN=3E7")), 4, "SYN", "SYW"},
      {one_case(compo("IGEN=1,MW=61")), 4, "MW", "AMW"},
      {one_case(" $START NTYPE=3 $END\n $SYN NCOMP=1,NROWS=8 $END\n"), 3, "NROWS", "NROWG"},
      {one_case(shake("FORCO(1)=1")), 5, "FORCO", "FORC0"},
      {one_case(" $START NTYPE=4 $END\n $SHAKE\n NAXLF=12,\n $END\n"), 4, "NAXLF", "NAXLE"},
      {one_case(shake("PDS(1)=1")), 5, "PDS", "PSD"},
  };
  for (const auto& s : slips) {
    SCOPED_TRACE(s.name);
    expect_error(s.deck, s.line, s.name, {s.name, "did you mean " + s.suggestion + "?"});
  }
}

TEST(DynalistDeck, VariableOfAnotherGroup) {
  expect_error(one_case(compo("NU=1,NFREE=1,NAXLE=2")), 4, "NAXLE",
               {"NAXLE is a variable of $SHAKE, not of $COMPO"});
  // A $START item inside $COMPO: its terminator is probably missing.
  expect_error(" T\n $START NTYPE=1 $END\n $COMPO NU=1,NFREE=1\n NTYPE=5 $END\n", 4, "NTYPE",
               {"$START", "terminator"});
}

TEST(DynalistDeck, IndicesOutsideTheVariable) {
  expect_error(one_case(compo("NU=2,NFREE=2,AMASS(3,1)=1")), 4, "AMASS",
               {"AMASS(3,1) is outside AMASS", "2 x 2"});
  expect_error(one_case(compo("NU=2,NFREE=2,PHI(1,0)=1")), 4, "PHI",
               {"index 0 of PHI", "start at 1"});
  expect_error(one_case(shake("LAXLE(2)=3")), 5, "LAXLE",
               {"LAXLE(2) is outside LAXLE", "NAXLE = 1"});
  expect_error(one_case(shake("NPLOT(-1)=1")), 5, "NPLOT", {"index -1"});
  expect_error(one_case(compo("NU(1)=2")), 4, "NU", {"single value, not an array"});
  expect_error(one_case(compo("NU=1,NFREE=1,AMASS(1)=2")), 4, "AMASS", {"is a matrix"});
  expect_error(one_case(shake("PHASE(1,1)=2")), 5, "PHASE", {"is a vector"});
  expect_error(one_case(compo("NU=1,NFREE=1,AMASS(1,1,1)=2")), 4, "AMASS",
               {"at most two indices"});
}

TEST(DynalistDeck, ListsRunningPastTheEnd) {
  expect_error(one_case(shake("FORC0(1)=1,\n 2")), 6, "FORC0",
               {"runs past the end of FORC0", "NAXLE = 1", "FORC0(2)"});
  expect_error(one_case(compo("NU=2,NFREE=2,STIFF(2,2)=1,2")), 4, "STIFF",
               {"runs past the end of STIFF", "2 x 2"});
  expect_error(one_case(" $START NTYPE=3 $END\n $SYN NCOMP=2,PRENAM(1)=1,2,1 $END\n"), 3,
               "PRENAM", {"NCOMP = 2"});
  expect_error(one_case(shake("NPSD=2,PSD(1)=1,1,1,CYCLS(1)=.1,10")), 5, "PSD", {"NPSD = 2"});
  expect_error(one_case(shake("NLOOK=1,NPLOT(1)=1,1")), 5, "NPLOT", {"NLOOK = 1"});
  expect_error(one_case(shake("MODES(1)=1")), 5, "MODES", {"MORE = 0"});
  expect_error(one_case(" $START NTYPE=3 $END\n $SYN NCOMP=1,PRENAM=1,NROWG=1,\n"
                        " KDEP(1)=1,2 $END\n"),
               4, "KDEP", {"NROWG = 1"});
  expect_error(one_case(" $START NTYPE=2 $END\n $EDITT NMODE2=2,1,\n MODES(1,1)=1,2,3\n"
                        " MODES(1,2)=1 $END\n"),
               4, "MODES", {"MODES(3,1) is beyond the 2 modes kept of component 1"});
  expect_error(one_case(" $START NTYPE=2 $END\n $EDITT NMODE2=2,\n MODES(1,1)=1,2,\n"
                        " MODES(1,2)=4 $END\n"),
               5, "MODES", {"column 2", "NMODE2 has 1 element"});
}

TEST(DynalistDeck, RequiredElements) {
  expect_error(one_case(" $START NTYPE=2 $END\n $EDITT NMODE2=3,\n MODES(1,1)=1,2 $END\n"), 3,
               "MODES", {"MODES(3,1) is not given", "NMODE2(1) = 3"});
  expect_error(one_case(" $START NTYPE=2 $END\n $EDITT NMODE2=2,\n MODES(1,1)=4,4 $END\n"), 3,
               "MODES", {"mode 4 of component 1 is listed twice"});
  expect_error(one_case(" $START NTYPE=2 $END\n $EDITT\n MODES(1,1)=4 $END\n"), 3, "NMODE2",
               {"NMODE2 is not given"});
  expect_error(one_case(" $START NTYPE=3 $END\n $SYN NCOMP=3,PRENAM=1,2 $END\n"), 3, "PRENAM",
               {"PRENAM(3) is not given", "NCOMP = 3"});
  expect_error(one_case(" $START NTYPE=4 $END\n $SHAKE NAXLE=2,LAXLE=1,NLOOK=1,LOOK=1,"
                        "OMIN=1,OMAX=2,NSTEP=1 $END\n"),
               3, "LAXLE", {"LAXLE(2) is not given"});
  expect_error(one_case(compo("NFREE=2")), 3, "NU", {"NU is not given", "IGEN=0"});
  expect_error(one_case(compo("NU=2")), 3, "NFREE", {"NCON + NRIGS + NFREE = 0 + 0 + 0 = 0"});
  expect_error(one_case(" $START NTYPE=4 $END\n $SHAKE NLOOK=1,LOOK=1,OMIN=1,OMAX=2,NSTEP=1"
                        " $END\n"),
               3, "NAXLE", {"NAXLE is not given"});
  expect_error(one_case(shake("OMIN=0")), 5, "OMIN", {"OMIN=0", "> 0"});
  expect_error(one_case(shake("OMAX=.05")), 5, "OMAX", {"above OMIN"});
}

TEST(DynalistDeck, IntegerVariablesTakeIntegers) {
  expect_error(one_case(" $START NTYPE=1. $END\n"), 2, "NTYPE",
               {"\"1.\" is not an integer", "NTYPE is an INTEGER"});
  expect_error(one_case(compo("NU=2.5,NFREE=2")), 4, "NU", {"\"2.5\" is not an integer"});
  expect_error(one_case(shake("NPLOT(1)=1E0")), 5, "NPLOT", {"not an integer"});
  expect_error(one_case(compo("NU=99999999999,NFREE=2")), 4, "NU",
               {"out of the range of an INTEGER"});
  expect_error(one_case(compo("NU=X1,NFREE=2")), 4, "NU", {"missing value after NU="});
}

TEST(DynalistDeck, MalformedAndNonFiniteNumbers) {
  expect_error(one_case(compo("IGEN=1,DLW=.,DYW=.")), 4, "DLW", {"\".\" is not a number"});
  expect_error(one_case(compo("IGEN=1,VELO=1.5.2")), 4, "VELO", {"\"1.5.2\" is not a number"});
  expect_error(one_case(compo("IGEN=1,VELO=1E999")), 4, "VELO", {"out of the range of a double"});
  expect_error(one_case(compo("IGEN=1,VELO=1D-400")), 4, "VELO", {"out of the range"});
  expect_error(one_case(compo("IGEN=1,VELO=1=2")), 4, "VELO", {"unexpected '='"});
  expect_error(one_case(compo("IGEN=1,VELO 450")), 4, "VELO", {"expected '=' after VELO"});
  expect_error(one_case(compo("IGEN=1,VELO=1,2")), 4, "VELO",
               {"VELO is a single value; the item gives a list of 2"});
}

TEST(DynalistDeck, FlagsAndCountsInRange) {
  expect_error(" T\n $START NTYPE=6 $END\n", 2, "NTYPE", {"NTYPE=6 is out of range"});
  expect_error(" T\n $START IFOUT=1 $END\n", 2, "NTYPE", {"NTYPE is not given"});
  expect_error(" T\n $START NTYPE=1,IRESP=3 $END\n", 2, "IRESP", {"IRESP=3"});
  expect_error(one_case(compo("IGEN=3")), 4, "IGEN", {"IGEN=3 is out of range"});
  expect_error(one_case(compo("NU=1,NFREE=1,ISYMK=2")), 4, "ISYMK", {"ISYMK=2"});
  expect_error(one_case(compo("NU=1,NFREE=1,NCON=-1")), 4, "NCON", {"NCON=-1 is out of range"});
  expect_error(one_case(shake("KIND=3")), 5, "KIND",
               {"KIND=3 is out of range", "0 (displacement)"});
  expect_error(one_case(shake("NPSD=1,PSD=1,CYCLS=1")), 5, "NPSD", {"NPSD=1"});
  expect_error(one_case(shake("OMAX=100,NPSD=3,PSD(1)=9E-3,9E-3,9E-9,CYCLS(1)=.01,.1,10")), 5,
               "CYCLS", {"does not bound", "OMAX=100"});
  expect_error(one_case(shake("NPSD=2,PSD(1)=1,1,CYCLS(1)=10,.01")), 5, "CYCLS", {"ascending"});
  expect_error(one_case(shake("NPSD=2,PSD(1)=1,0,CYCLS(1)=.01,100")), 5, "PSD", {"PSD(2)=0"});
  expect_error(one_case(shake("NPSD=2,PSD(1)=1,1,CYCLS(1)=.01,100,ISIN=1,HERTZ=1")), 5, "ISIN",
               {"not both"});
  expect_error(one_case(shake("ISIN=1")), 5, "HERTZ", {"HERTZ=0 with ISIN=1"});
  expect_error(one_case(shake("SIZE=0")), 5, "SIZE", {"SIZE=0"});
  expect_error(one_case(shake("LOOK(1)=0")), 5, "LOOK", {"LOOK(1)=0 is out of range"});
  expect_error(one_case(" $START NTYPE=3 $END\n $SYN NCOMP=1,PRENAM=1,NROWG=2,\n"
                        " KDEP=3,3 $END\n"),
               4, "KDEP", {"coordinate 3 is listed twice"});
}

TEST(DynalistDeck, MatricesWithGeneratedComponents) {
  expect_error(one_case(compo("IGEN=1,\n STIFF(1,1)=1")), 5, "STIFF",
               {"STIFF is given with IGEN=1", "car model generates"});
  expect_error(one_case(compo("IGEN=2,NU=8")), 4, "NU", {"NU=8 with IGEN=2", "NU = NFREE = 6"});
  expect_error(one_case(shake("IGEN=1,FORC0(1)=2")), 5, "FORC0", {"FORC0 is given with IGEN=1"});
}

TEST(DynalistDeck, AbsurdSizesBeforeAllocation) {
  expect_error(one_case(compo("NU=100000000,NFREE=100000000")), 4, "NU",
               {"NU=100000000 is more than the 2000 kytoon allows"});
  expect_error(one_case(compo("NU=10,NCON=1500,NFREE=1500")), 4, "NFREE",
               {"NCON + NRIGS + NFREE = 1500 + 0 + 1500 = 3000", "1 to 2000"});
  expect_error(one_case(" $START NTYPE=3 $END\n $SYN NCOMP=1,PRENAM=1,NROWG=1,KDEP=1,\n"
                        " G(1,2000000000)=1 $END\n"),
               4, "G", {"G(1,2000000000) is outside G"});
  expect_error(one_case(" $START NTYPE=3 $END\n $SYN NCOMP=1,PRENAM=1,NROWG=1000,\n"
                        " G(1,19000)=1 $END\n"),
               4, "G", {"1000 x 19000", "more than the 4000000"});
  expect_error(one_case(shake("NSTEP=1000000000")), 5, "NSTEP",
               {"NSTEP=1000000000 is more than the 100000 kytoon allows"});
  expect_error(one_case(" $START NTYPE=2 $END\n $EDITT NMODE2(5000)=1 $END\n"), 3, "NMODE2",
               {"NMODE2(5000) is outside NMODE2"});
  expect_error(one_case(" $START NTYPE=2 $END\n $EDITT NMODE2=2000000000 $END\n"), 3, "NMODE2",
               {"NMODE2(1)=2000000000 is out of range"});
}

TEST(DynalistDeck, GroupsOutOfPlace) {
  expect_error(one_case(" $START NTYPE=2 $END\n $COMPO NU=1,NFREE=1 $END\n"), 3, "$COMPO",
               {"expected $EDITT, which $START NTYPE=2 at line 2 calls for"});
  expect_error(one_case(" $COMPO NU=1,NFREE=1 $END\n"), 2, "$COMPO", {"expected $START"});
  expect_error(one_case(" $START NTYPE=1 $END\n $COMP NU=1 $END\n"), 3, "$COMP",
               {"unknown NAMELIST group", "did you mean $COMPO?"});
  expect_error(" $START NTYPE=5 $END\n", 1, "$START", {"title card"});
  expect_error(one_case(" NTYPE=1\n"), 2, "", {"expected $START", "NTYPE=1"});
  expect_error(" T\n $START NTYPE=5 $END\n $END\n", 3, "$END", {"terminator"});
}

TEST(DynalistDeck, DeckEndingEarly) {
  expect_error(" T\n $START NTYPE=1 $END\n $COMPO NU=1,\n", 3, "$COMPO",
               {"not closed by $END, $, &END or / before the end of the deck"});
  expect_error(" T\n $START NTYPE=1 $END\n", 2, "$COMPO",
               {"the deck ends before $COMPO, which $START NTYPE=1 at line 2 calls for"});
  expect_error(" T\n $START NTYPE=1 $END\n $COMPO NU=1,NFREE=1 $END\n\n", 4, "$START",
               {"ends inside the case that begins at line 1", "NTYPE=5"});
  expect_error(" T\n", 1, "$START", {"ends inside the case"});
  expect_error("", 1, "", {"holds no case"});
  expect_error("\n  \n", 2, "", {"holds no case"});
  // A group left open runs into the next $START.
  expect_error(" T\n $START NTYPE=1 $END\n $COMPO NU=1,NFREE=1\n $START NTYPE=5 $END\n", 3,
               "$COMPO", {"is not closed", "before $START at line 4"});
}

TEST(DynalistDeck, TextAfterTheTerminator) {
  expect_error(" T\n $START NTYPE=5 $END  X\n", 2, "$START", {"\"X\" after the end of $START"});
  expect_error(" T\n $START NTYPE=5,$ 3\n", 2, "$START", {"\"3\" after the end"});
  // Blanks after it are fine.
  EXPECT_EQ(read(" T\n $START NTYPE=5,$   \t\n").size(), 1u);
}

TEST(DynalistDeck, StrayTextInAGroup) {
  expect_error(one_case(compo("5, NU=1,NFREE=1")), 4, "$COMPO",
               {"expected a variable name of $COMPO, found \"5\""});
  expect_error(one_case(compo("NU=1,NFREE=1 &X")), 4, "&X", {"unexpected inside $COMPO"});
}

TEST(DynalistDeck, NotUtf8) {
  expect_error(" T\xE9\n $START NTYPE=5 $END\n", 1, "", {"not UTF-8"});
}

TEST(DynalistDeck, TitleIsColumnsOneToEighty) {
  const std::string title(85, 'A');
  const auto cases = read(" " + title + "\n $START NTYPE=5 $END\n");
  EXPECT_EQ(cases[0].title, std::string(79, 'A'));
}

}  // namespace
}  // namespace kytoon::app::dynalist
