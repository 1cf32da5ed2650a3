#include "ringtune/eval/trace.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace ringtune {

const char* CsvHeader() {
  return "t,pl_x,pl_y,pl_z,pf_x,pf_y,pf_z,vf_x,vf_y,vf_z,q_x,q_y,q_z,f1,f2,ring_error,"
         "vref_x,vref_y,vref_z,s_x,s_y,s_z,xi_x,xi_y,xi_z,ud_x,ud_y,ud_z,u_x,u_y,u_z";
}

namespace {
constexpr size_t kChunkBytes = 1 << 20;
}  // namespace

CsvRecorder::CsvRecorder(long every, long last_step, AtomicFile* out)
    : every_(every), last_(last_step), out_(out) {
  rows_.reserve(kChunkBytes + 4096);
  rows_ += CsvHeader();
  rows_ += '\n';
}

void CsvRecorder::Finish() {
  out_->Write(rows_);
  rows_.clear();
}

void CsvRecorder::operator()(const Sample& s) {
  if (s.k % every_ != 0 && s.k != last_) return;
  auto v3 = [this](const Vec3& v) {
    fmt::format_to(std::back_inserter(rows_), ",{:.12g},{:.12g},{:.12g}", v.x(), v.y(), v.z());
  };
  fmt::format_to(std::back_inserter(rows_), "{:.12g}", s.t);
  v3(s.leader.p);
  v3(s.x.p);
  v3(s.x.v);
  v3(s.out.ring.q);
  fmt::format_to(std::back_inserter(rows_), ",{:.12g},{:.12g},{:.12g}", s.out.ring.f1,
                 s.out.ring.f2, s.ring_error);
  v3(s.out.vref);
  v3(s.out.s);
  v3(s.x.xi);
  v3(s.out.ud);
  v3(s.out.u);
  rows_ += '\n';
  if (rows_.size() >= kChunkBytes) Finish();
}

void SeriesExtremes::operator()(const Sample& s) {
  auto take = [](double x, double* lo, double* hi) {
    if (!std::isfinite(x)) return;  // an overflowed value says nothing about the range
    *lo = std::min(*lo, x);
    *hi = std::max(*hi, x);
  };
  take(s.out.ring.f1, &f1_min, &f1_max);
  take(s.out.ring.f2, &f2_min, &f2_max);
  for (int i = 0; i < 3; ++i) take(s.out.u[i], &u_min[i], &u_max[i]);
}

}  // namespace ringtune
