#include <memory>
#include <iostream>
#include "core/initial_guess.hpp"
#include "core/cav_transcription.hpp"
#include "core/ipopt_solver.hpp"
#include "core/continuation.hpp"
#include <chrono>
using namespace cavopt;
std::vector<std::pair<std::string,std::string>> Extra(const char* env){
  std::vector<std::pair<std::string,std::string>> out; if(!getenv(env)) return out; std::string e=getenv(env); size_t pos=0;
  while(pos<e.size()){ size_t c=e.find(',',pos); if(c==std::string::npos)c=e.size(); auto kv=e.substr(pos,c-pos); auto eq=kv.find('='); out.push_back({kv.substr(0,eq),kv.substr(eq+1)}); pos=c+1;}
  return out;
}
int main(int argc, char** argv){
  CavParameters p = CavParameters::Nominal();
  GuessOptions go;
  GuessResult g = GenerateInitialGuess(p, go);
  std::cout << "guess obj " << g.objective << " miss " << g.miss_m << " V " << g.impact_speed << " gam " << g.impact_gamma*180/M_PI << " tf " << g.impact_time << "\n";
  std::unique_ptr<LglTrajectory> sol; std::unique_ptr<CavTranscription> prev; StartPoint last;
  for (int a = 1; a < argc; ++a) {
    int M = atoi(argv[a]);
    CavTranscription t2(p, M-1); StartPoint s2;
    s2.x = t2.Sample(g.trajectory); if (prev) { s2 = TransferSolution(*prev, last, t2); if(getenv("NODUAL")) s2.lambda.resize(0);}
    IpoptSolver::Options o; o.max_iterations = 500; o.extra = Extra(a==argc-1 ? "XLAST" : "XOPT");
    IpoptSolver::Summary s;
    IpoptSolver::Solve(o, t2, s2, &s); sol = std::make_unique<LglTrajectory>(t2.Decode(s.x)); prev = std::make_unique<CavTranscription>(t2); last.x=s.x; last.lambda=s.lambda; last.z_lo=s.z_lo; last.z_up=s.z_up;
    std::cout << "M=" << M << " J=" << s.objective << " it=" << s.iterations << " t=" << s.solve_seconds << " tf=" << sol->FinalTime() << " " << ToString(s.status) << " viol " << s.max_violation << std::endl;
  }
  if (getenv("PRINT")) for(int k=0;k<sol->NumNodes();k+=std::max(1,sol->NumNodes()/30)){ auto v=sol->Node(k); double r=v.head<3>().norm();
    std::cout << sol->Times()(k) << " h=" << (r-p.model.re)/1e3 << " V=" << v.segment<3>(3).norm() << " a=" << v(6)*180/M_PI << " s=" << v(7)*180/M_PI << "\n";}
}
