#include "oba/qp/qps.h"

#include "oba/qp/problem_builder.h"

#include <charconv>
#include <cstdio>
#include <cmath>
#include <fstream>
#include <istream>
#include <ostream>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace oba::qp {

QpsError::QpsError(const std::string& source, int line, const std::string& message)
    : std::runtime_error(source + ":" + std::to_string(line) + ": " + message), line_(line) {}

namespace {

enum class Section { None, Name, Rows, Columns, Rhs, Ranges, Bounds, QuadTriangle, QuadFull, End };

enum class RowType : char { N = 'N', E = 'E', L = 'L', G = 'G' };

// Splits a line into at most 8 whitespace-separated tokens (no MPS line has more).
// "'text'", built with append: GCC 12 warns falsely (-Wrestrict) on "'" + std::string.
std::string quoted(std::string_view text) {
  std::string out;
  out.reserve(text.size() + 2);
  out.push_back('\'');
  out.append(text);
  out.push_back('\'');
  return out;
}

int tokenize(std::string_view line, std::string_view (&tokens)[8]) {
  int count = 0;
  std::size_t i = 0;
  while (i < line.size() && count < 8) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    if (i >= line.size()) break;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
    tokens[count++] = line.substr(start, i - start);
  }
  return count;
}

class Reader {
 public:
  Reader(std::istream& in, const std::string& source) : in_(in), source_(source) {}

  Problem read() {
    std::string line;
    std::string_view tok[8];
    while (std::getline(in_, line)) {
      ++line_number_;
      if (line.empty() || line[0] == '*') continue;
      const int count = tokenize(line, tok);
      if (count == 0) continue;
      if (line[0] != ' ' && line[0] != '\t') {
        start_section(tok, count);
        if (section_ == Section::End) break;
        continue;
      }
      switch (section_) {
        case Section::Rows: read_row(tok, count); break;
        case Section::Columns: read_column(tok, count); break;
        case Section::Rhs: read_pairs(tok, count, &Reader::apply_rhs); break;
        case Section::Ranges: read_pairs(tok, count, &Reader::apply_range); break;
        case Section::Bounds: read_bound(tok, count); break;
        case Section::QuadTriangle:
        case Section::QuadFull: read_quadratic(tok, count); break;
        default: fail("data line outside a section");
      }
    }
    if (section_ != Section::End) fail("missing ENDATA");
    if (objective_row_ < 0) fail("no objective (N) row");
    return finish();
  }

 private:
  [[noreturn]] void fail(const std::string& message) const { throw QpsError(source_, line_number_, message); }

  double number(std::string_view s) const {
    double value = 0.0;
    if (!s.empty() && s[0] == '+') s.remove_prefix(1);  // from_chars does not take a '+'
    if (s.empty()) fail("empty number");
    const char* end = s.data() + s.size();
    auto [ptr, ec] = std::from_chars(s.data(), end, value);
    if (ec == std::errc::result_out_of_range) return s[0] == '-' ? -kInfinity : kInfinity;
    if (ec != std::errc() || ptr != end || std::isnan(value)) fail(quoted(s) + " is not a number");
    // 1e30 and beyond is the MPS way of writing infinity.
    if (value >= 1e30) return kInfinity;
    if (value <= -1e30) return -kInfinity;
    return value;
  }

  void start_section(const std::string_view (&tok)[8], int count) {
    const std::string_view word = tok[0];
    if (word == "NAME") {
      section_ = Section::Name;
      if (count > 1) name_ = std::string(tok[1]);
    } else if (word == "ROWS") section_ = Section::Rows;
    else if (word == "COLUMNS") section_ = Section::Columns;
    else if (word == "RHS") section_ = Section::Rhs;
    else if (word == "RANGES") section_ = Section::Ranges;
    else if (word == "BOUNDS") section_ = Section::Bounds;
    else if (word == "QUADOBJ" || word == "QSECTION") section_ = Section::QuadTriangle;
    else if (word == "QMATRIX") section_ = Section::QuadFull;
    else if (word == "ENDATA") section_ = Section::End;
    else if (word == "OBJSENSE") {
      if (count > 1 && (tok[1] == "MAX" || tok[1] == "MAXIMIZE")) fail("OBJSENSE MAX is not supported (a QP must be minimised)");
      section_ = Section::Name;  // a following MIN line is tolerated
    } else fail("unknown section '" + std::string(word) + "'");
  }

  void read_row(const std::string_view (&tok)[8], int count) {
    if (count != 2 || tok[0].size() != 1) fail("a ROWS line is 'TYPE NAME'");
    const char type = tok[0][0];
    if (type != 'N' && type != 'E' && type != 'L' && type != 'G') fail("unknown row type '" + std::string(tok[0]) + "'");
    const std::string row_name(tok[1]);
    if (row_index_.count(row_name) || row_name == objective_name_) fail("row '" + row_name + "' defined twice");
    if (type == 'N' && objective_row_ < 0) {
      objective_row_ = 0;
      objective_name_ = row_name;
      return;
    }
    row_index_.emplace(row_name, static_cast<int>(row_types_.size()));
    row_types_.push_back(static_cast<RowType>(type));
    rhs_.push_back(0.0);
    range_.push_back(std::nan(""));
  }

  // Returns -1 for the objective row.
  int row(std::string_view name) const {
    if (name == objective_name_) return -1;
    const auto it = row_index_.find(std::string(name));
    if (it == row_index_.end()) fail("unknown row '" + std::string(name) + "'");
    return it->second;
  }

  int column(std::string_view name) const {
    const auto it = column_index_.find(std::string(name));
    if (it == column_index_.end()) fail("unknown column '" + std::string(name) + "'");
    return it->second;
  }

  void read_column(const std::string_view (&tok)[8], int count) {
    if (count >= 2 && tok[1] == "'MARKER'") return;  // integer markers: read as continuous
    if (count != 3 && count != 5) fail("a COLUMNS line is 'COLUMN ROW VALUE [ROW VALUE]'");
    if (tok[0] != last_column_) {
      const std::string col_name(tok[0]);
      if (column_index_.count(col_name)) fail("column '" + col_name + "' is not contiguous");
      column_index_.emplace(col_name, static_cast<int>(column_index_.size()));
      last_column_ = col_name;
      builder_.add_variable(0.0, kInfinity);
      lower_given_.push_back(false);
    }
    const int col = builder_.num_variables() - 1;
    for (int k = 1; k + 1 < count; k += 2) {
      const int r = row(tok[k]);
      const double value = number(tok[k + 1]);
      if (std::isinf(value)) fail("infinite coefficient");
      if (r < 0) builder_.add_linear(col, value);
      else builder_.add_coefficient(r, col, value);
    }
  }

  void apply_rhs(int r, double value) {
    if (r < 0) r_ = -value;
    else rhs_[static_cast<std::size_t>(r)] = value;
  }

  void apply_range(int r, double value) {
    if (r < 0) fail("RANGES on the objective row");
    range_[static_cast<std::size_t>(r)] = value;
  }

  // RHS and RANGES lines: [SET] ROW VALUE [ROW VALUE]; an odd token count means
  // the set name is present.
  void read_pairs(const std::string_view (&tok)[8], int count, void (Reader::*apply)(int, double)) {
    const int first = (count % 2 == 1) ? 1 : 0;
    if (count < 2 || count - first > 4) fail("expected '[SET] ROW VALUE [ROW VALUE]'");
    for (int k = first; k + 1 < count; k += 2) {
      const double value = number(tok[k + 1]);
      if (std::isinf(value)) fail("infinite right-hand side or range");
      (this->*apply)(row(tok[k]), value);
    }
  }

  void read_bound(const std::string_view (&tok)[8], int count) {
    if (count < 2) fail("a BOUNDS line is 'TYPE [SET] COLUMN [VALUE]'");
    const std::string_view type = tok[0];
    const bool needs_value = !(type == "FR" || type == "MI" || type == "PL" || type == "BV");
    const int expected = needs_value ? 3 : 2;  // without the set name
    if (count != expected && count != expected + 1) fail("a BOUNDS line is 'TYPE [SET] COLUMN" + std::string(needs_value ? " VALUE'" : "'"));
    const int name_at = count == expected ? 1 : 2;
    const int j = column(tok[name_at]);
    const double value = needs_value ? number(tok[name_at + 1]) : 0.0;
    double& lo = xl_ref(j);
    double& hi = xu_ref(j);
    if (type == "UP" || type == "UI") {
      hi = value;
      if (value < 0.0 && !lower_given_[static_cast<std::size_t>(j)] && lo == 0.0) lo = -kInfinity;
    } else if (type == "LO" || type == "LI") {
      lo = value;
      lower_given_[static_cast<std::size_t>(j)] = true;
    } else if (type == "FX") {
      lo = hi = value;
      lower_given_[static_cast<std::size_t>(j)] = true;
    } else if (type == "FR") {
      lo = -kInfinity;
      hi = kInfinity;
    } else if (type == "MI") {
      lo = -kInfinity;
      lower_given_[static_cast<std::size_t>(j)] = true;
    } else if (type == "PL") {
      hi = kInfinity;
    } else if (type == "BV") {
      lo = 0.0;
      hi = 1.0;
    } else {
      fail("unsupported bound type '" + std::string(type) + "'");
    }
    if (lo > hi) fail("bounds of column '" + std::string(tok[name_at]) + "' cross");
  }

  void read_quadratic(const std::string_view (&tok)[8], int count) {
    if (count != 3) fail("a QUADOBJ line is 'COLUMN COLUMN VALUE'");
    const int i = column(tok[0]);
    const int j = column(tok[1]);
    const double value = number(tok[2]);
    if (std::isinf(value)) fail("infinite quadratic coefficient");
    // QMATRIX lists both triangles: keep one.
    if (section_ == Section::QuadFull && i > j) return;
    builder_.add_quadratic(i, j, value);
  }

  // Bounds are held in the builder; these give write access through a copy kept here.
  double& xl_ref(int j) { ensure_bounds(); return xl_[static_cast<std::size_t>(j)]; }
  double& xu_ref(int j) { ensure_bounds(); return xu_[static_cast<std::size_t>(j)]; }
  void ensure_bounds() {
    const auto n = static_cast<std::size_t>(builder_.num_variables());
    if (xl_.size() != n) {
      xl_.assign(n, 0.0);
      xu_.assign(n, kInfinity);
    }
  }

  Problem finish() {
    ensure_bounds();
    for (int j = 0; j < builder_.num_variables(); ++j)
      builder_.set_variable_bounds(j, xl_[static_cast<std::size_t>(j)], xu_[static_cast<std::size_t>(j)]);
    for (std::size_t i = 0; i < row_types_.size(); ++i) {
      const double b = rhs_[i];
      const double range = range_[i];
      const bool ranged = !std::isnan(range);
      double lo = -kInfinity;
      double hi = kInfinity;
      switch (row_types_[i]) {
        case RowType::N: break;
        case RowType::E:
          lo = hi = b;
          if (ranged && range > 0) hi = b + range;
          if (ranged && range < 0) lo = b + range;
          break;
        case RowType::L:
          hi = b;
          if (ranged) lo = b - std::abs(range);
          break;
        case RowType::G:
          lo = b;
          if (ranged) hi = b + std::abs(range);
          break;
      }
      builder_.add_row(lo, hi);
    }
    builder_.add_constant(r_);
    Problem p;
    p.name = name_;
    builder_.build(p);
    return p;
  }

  std::istream& in_;
  std::string source_;
  int line_number_ = 0;
  Section section_ = Section::None;
  std::string name_;
  std::string objective_name_;
  int objective_row_ = -1;
  std::unordered_map<std::string, int> row_index_, column_index_;
  std::string last_column_;
  std::vector<RowType> row_types_;
  std::vector<double> rhs_, range_, xl_, xu_;
  std::vector<bool> lower_given_;
  double r_ = 0.0;
  ProblemBuilder builder_;
};

// Shortest decimal form that reads back to the same double.
std::string format(double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

std::string numbered(char prefix, int index, int width) {
  // Built in a buffer: GCC 12 warns falsely (-Wrestrict) on char + std::string.
  char buffer[24];
  const int length = std::snprintf(buffer, sizeof buffer, "%c%0*d", prefix, width, index);
  return std::string(buffer, static_cast<std::size_t>(length));
}

int name_width(int count) {
  int width = 4;
  for (int limit = 10000; count > limit && width < 10; limit *= 10) ++width;
  return width;
}

}  // namespace

Problem read_qps(std::istream& in, const std::string& source) { return Reader(in, source).read(); }

Problem read_qps_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw QpsError(path, 0, "cannot open file");
  return read_qps(in, path);
}

void write_qps(std::ostream& out, const Problem& p) {
  validate(p);
  const int n = p.num_variables();
  const int m = p.num_constraints();
  const int rw = name_width(m);
  const int cw = name_width(n);
  out << "NAME " << (p.name.empty() ? "OBA" : p.name) << "\nROWS\n N OBJ\n";
  for (int i = 0; i < m; ++i) {
    const double lo = p.l[i], hi = p.u[i];
    const char type = lo == hi ? 'E' : (std::isinf(lo) && std::isinf(hi)) ? 'N' : std::isinf(lo) ? 'L' : 'G';
    out << ' ' << type << ' ' << numbered('R', i, rw) << '\n';
  }
  out << "COLUMNS\n";
  for (int j = 0; j < n; ++j) {
    const std::string col = numbered('C', j, cw);
    // Every column gets a line, even an empty one, so the reader sees it.
    if (p.q[j] != 0.0 || p.A.col(j).nonZeros() == 0) out << ' ' << col << " OBJ " << format(p.q[j]) << '\n';
    for (SparseMatrix::InnerIterator it(p.A, j); it; ++it)
      out << ' ' << col << ' ' << numbered('R', static_cast<int>(it.row()), rw) << ' ' << format(it.value()) << '\n';
  }
  out << "RHS\n";
  if (p.r != 0.0) out << " RHS OBJ " << format(-p.r) << '\n';
  bool any_range = false;
  for (int i = 0; i < m; ++i) {
    const double lo = p.l[i], hi = p.u[i];
    const double b = lo == hi ? hi : std::isinf(lo) ? hi : lo;
    if (std::isfinite(b) && b != 0.0) out << " RHS " << numbered('R', i, rw) << ' ' << format(b) << '\n';
    any_range = any_range || (std::isfinite(lo) && std::isfinite(hi) && lo != hi);
  }
  if (any_range) {
    out << "RANGES\n";
    for (int i = 0; i < m; ++i)
      if (std::isfinite(p.l[i]) && std::isfinite(p.u[i]) && p.l[i] != p.u[i])
        out << " RNG " << numbered('R', i, rw) << ' ' << format(p.u[i] - p.l[i]) << '\n';
  }
  out << "BOUNDS\n";
  for (int j = 0; j < n; ++j) {
    const std::string col = numbered('C', j, cw);
    const double lo = p.xl[j], hi = p.xu[j];
    if (lo == hi) {
      out << " FX BND " << col << ' ' << format(lo) << '\n';
      continue;
    }
    if (std::isinf(lo) && std::isinf(hi)) {
      out << " FR BND " << col << '\n';
      continue;
    }
    if (std::isinf(lo)) out << " MI BND " << col << '\n';
    // LO is written whenever the lower bound differs from the default, and
    // also before a negative UP, which would otherwise mean lower = −∞.
    else if (lo != 0.0 || hi < 0.0) out << " LO BND " << col << ' ' << format(lo) << '\n';
    if (std::isfinite(hi)) out << " UP BND " << col << ' ' << format(hi) << '\n';
  }
  if (p.P.nonZeros() > 0) {
    out << "QUADOBJ\n";
    // The lower triangle column by column, i.e. the upper triangle row by row.
    const EigenSparse lower = p.P.transpose();
    for (int j = 0; j < n; ++j)
      for (EigenSparse::InnerIterator it(lower, j); it; ++it)
        out << ' ' << numbered('C', j, cw) << ' ' << numbered('C', static_cast<int>(it.row()), cw) << ' '
            << format(it.value()) << '\n';
  }
  out << "ENDATA\n";
}

void write_qps_file(const std::string& path, const Problem& problem) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path);
  write_qps(out, problem);
  if (!out) throw std::runtime_error("error writing " + path);
}

}  // namespace oba::qp
