// The summary's text form, without printf (newlib's double formatting allocates through its
// dtoa, and its output may differ from glibc's in the last digit): integer arithmetic on a
// correctly rounded scaled value, so the host and the image format one double identically.
#include <cmath>
#include <cstdint>
#include <cstring>

#include "gimbal/platform/mcu/selftest/selftest.hpp"

namespace gimbal::selftest {

namespace {

/// 10^n for 0 <= n <= 22, exact in a double.
double pow10_exact(int n) {
  double p = 1.0;
  for (int i = 0; i < n; ++i) {
    p *= 10.0;
  }
  return p;
}

/// v * 10^e, one correctly rounded operation per factor of up to 10^22.
double scale10(double v, int e) {
  while (e > 22) {
    v *= 1e22;
    e -= 22;
  }
  while (e < -22) {
    v /= 1e22;
    e += 22;
  }
  return e >= 0 ? v * pow10_exact(e) : v / pow10_exact(-e);
}

void append(char*& p, const char* s) {
  while (*s != '\0') {
    *p++ = *s++;
  }
}

}  // namespace

char* format_u64(std::uint64_t n, char* out) {
  char tmp[21];
  int len = 0;
  do {
    tmp[len++] = static_cast<char>('0' + static_cast<int>(n % 10U));
    n /= 10U;
  } while (n != 0U);
  for (int i = 0; i < len; ++i) {
    out[i] = tmp[len - 1 - i];
  }
  out[len] = '\0';
  return out;
}

char* format_double(double v, char* out, int digits) {
  digits = digits < 1 ? 1 : (digits > 17 ? 17 : digits);
  char* p = out;
  if (std::isnan(v)) {
    std::strcpy(out, "nan");
    return out;
  }
  if (std::signbit(v)) {
    *p++ = '-';
    v = -v;
  }
  if (std::isinf(v)) {
    append(p, "inf");
    *p = '\0';
    return out;
  }
  int e = 0;
  std::uint64_t m = 0;
  const auto limit = static_cast<std::uint64_t>(pow10_exact(digits));
  if (v != 0.0) {
    e = static_cast<int>(std::floor(std::log10(v)));
    // m = round(v * 10^(digits - 1 - e)) in [10^(digits-1), 10^digits); fix the estimate of e.
    for (int guard = 0; guard < 4; ++guard) {
      m = static_cast<std::uint64_t>(std::llround(scale10(v, digits - 1 - e)));
      if (m >= limit) {
        ++e;
      } else if (m < limit / 10U) {
        --e;
      } else {
        break;
      }
    }
  }
  char mant[21];
  format_u64(m, mant);
  const auto len = static_cast<int>(std::strlen(mant));
  for (int i = len; i < digits; ++i) {  // v == 0
    mant[i] = '0';
  }
  *p++ = mant[0];
  if (digits > 1) {
    *p++ = '.';
    for (int i = 1; i < digits; ++i) {
      *p++ = mant[i];
    }
  }
  *p++ = 'e';
  *p++ = e < 0 ? '-' : '+';
  const int ae = e < 0 ? -e : e;
  if (ae < 10) {
    *p++ = '0';
  }
  char exp[21];
  append(p, format_u64(static_cast<std::uint64_t>(ae), exp));
  *p = '\0';
  return out;
}

void format_summary(const SelftestConfig& config, const SelftestSummary& s,
                    void (*write)(const char*)) {
  char buf[40];
  auto line_d = [&](const char* key, double v) {
    write("selftest.");
    write(key);
    write(" = ");
    write(format_double(v, buf));
    write("\n");
  };
  auto line_u = [&](const char* key, std::uint64_t v) {
    write("selftest.");
    write(key);
    write(" = ");
    write(format_u64(v, buf));
    write("\n");
  };
  write("selftest: paper scenario (shortened), closed loop, bias estimation ");
  write(config.bias_estimation ? "on" : "off");
  write(", seed ");
  write(format_u64(config.seed, buf));
  write("\n");
  line_d("duration_s", config.duration_s);
  line_d("sim_s", s.sim_s);
  line_u("inner_steps", s.inner_steps);
  line_d("los_drift_az_deg", s.los_drift_az_deg);
  line_d("los_drift_el_deg", s.los_drift_el_deg);
  line_d("los_drift_total_deg", s.los_drift_total_deg);
  line_d("los_drift_max_deg", s.los_drift_max_deg);
  line_d("bias_est_x_deg_h", s.bias_est_x_deg_h);
  line_d("bias_est_y_deg_h", s.bias_est_y_deg_h);
  line_d("bias_est_z_deg_h", s.bias_est_z_deg_h);
  line_d("bias_true_y_deg_h", s.bias_true_y_deg_h);
  line_d("bias_true_z_deg_h", s.bias_true_z_deg_h);
  line_d("bias_error_rms_y_deg_h", s.bias_error_rms_y_deg_h);
  line_d("bias_error_rms_z_deg_h", s.bias_error_rms_z_deg_h);
  line_d("bias_sigma_y_deg_h", s.bias_sigma_y_deg_h);
  line_d("bias_sigma_z_deg_h", s.bias_sigma_z_deg_h);
  line_d("att_err_deg", s.att_err_deg);
  line_d("last_nis", s.last_nis);
  line_d("torque_rms_a_N_m", s.torque_rms_a_N_m);
  line_d("torque_rms_e_N_m", s.torque_rms_e_N_m);
  line_d("psi_m_deg", s.psi_m_deg);
  line_d("theta_m_deg", s.theta_m_deg);
  line_u("saturated_steps", s.saturated_steps);
  line_u("ins_messages", s.ins_messages);
  line_u("updates_accepted", s.updates_accepted);
  line_u("updates_rejected", s.updates_rejected);
  if (s.failure == nullptr) {
    write("selftest: PASS\n");
  } else {
    write("selftest: FAIL (");
    write(s.failure);
    write(")\n");
  }
}

}  // namespace gimbal::selftest
