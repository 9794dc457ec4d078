#include "adcs/plant/trajectory_csv.h"

#include <cmath>
#include <stdexcept>

namespace adcs::plant {

const char* TrajectoryCsvWriter::Header() {
  return "t_s,q_x,q_y,q_z,q_w,w_x_radps,w_y_radps,w_z_radps,h_x_nms,h_y_nms,h_z_nms,"
         "hdot_x_nm,hdot_y_nm,hdot_z_nm,tw_cmd_x_nm,tw_cmd_y_nm,tw_cmd_z_nm,"
         "tw_applied_x_nm,tw_applied_y_nm,tw_applied_z_nm,tc_x_nm,tc_y_nm,tc_z_nm,"
         "s_x,s_y,s_z,td_x_nm,td_y_nm,td_z_nm,qe_x,qe_y,qe_z,we_x_radps,we_y_radps,we_z_radps";
}

TrajectoryCsvWriter::TrajectoryCsvWriter(const std::string& path, double plant_step_s,
                                         double every_s)
    : file_(std::fopen(path.c_str(), "w")), buffer_(new char[1 << 16]) {
  if (file_ == nullptr) throw std::runtime_error("cannot open CSV file '" + path + "' for writing");
  std::setvbuf(file_, buffer_.get(), _IOFBF, 1 << 16);
  keep_every_ = every_s > 0.0 ? std::max(1L, std::lround(every_s / plant_step_s)) : 1;
  std::fprintf(file_, "%s\n", Header());
}

TrajectoryCsvWriter::~TrajectoryCsvWriter() {
  if (file_ != nullptr) std::fclose(file_);
}

void TrajectoryCsvWriter::Add(const TrajectorySample& s) {
  if (count_++ % keep_every_ != 0) return;
  const auto& x = s.state;
  const auto v3 = [this](const auto& v) {
    std::fprintf(file_, ",%.9g,%.9g,%.9g", v(0), v(1), v(2));
  };
  std::fprintf(file_, "%.6f,%.12g,%.12g,%.12g,%.12g", s.t_s, x.q_IB()(0), x.q_IB()(1),
               x.q_IB()(2), x.q_IB()(3));
  v3(x.w_IB_B());
  v3(x.h_w_B());
  v3(x.hdot_w_B());
  v3(s.wheel_torque_cmd_nm);
  v3(s.wheel_torque_applied_nm);
  v3(-x.hdot_w_B());
  v3(s.sliding_variable);
  v3(s.disturbance_nm);
  v3(s.error.q_e);
  v3(s.error.w_e_radps);
  std::fputc('\n', file_);
}

}  // namespace adcs::plant
