#include "oba/qp/amd_ordering.h"

#include <amd.h>

#include <algorithm>

namespace oba::qp {

namespace {

std::size_t at(int k) { return static_cast<std::size_t>(k); }

}  // namespace

AmdOrdering::AmdOrdering() : control_(AMD_CONTROL) { amd_defaults(control_.data()); }

void AmdOrdering::compute(int n, std::span<const int> outer, std::span<const int> inner) {
  n_ = n;
  if (n == 0) return;
  pe_.resize(at(n) + 1);
  len_.resize(at(n));
  for (auto* v : {&nv_, &next_, &last_, &head_, &elen_, &degree_, &w_}) v->resize(at(n));
  // Lengths of the columns of A + Aᵀ without the diagonal.
  std::fill(len_.begin(), len_.end(), 0);
  for (int j = 0; j < n; ++j)
    for (int q = outer[at(j)]; q < outer[at(j) + 1]; ++q) {
      const int i = inner[at(q)];
      if (i >= j) continue;
      ++len_[at(i)];
      ++len_[at(j)];
    }
  pe_[0] = 0;
  for (int j = 0; j < n; ++j) pe_[at(j) + 1] = pe_[at(j)] + len_[at(j)];
  const int entries = pe_[at(n)];
  // amd_2 needs iwlen ≥ pfree + n; cholmod_amd gives it nnz/2 + n more
  // (fewer garbage collections), and so does this.
  iw_.resize(at(entries) + at(entries / 2) + at(n));
  // Each column filled in the order cholmod_copy fills it (w_ as the next
  // free place per column; amd_2 overwrites it).
  std::copy(pe_.begin(), pe_.end() - 1, w_.begin());
  for (int j = 0; j < n; ++j)
    for (int q = outer[at(j)]; q < outer[at(j) + 1]; ++q) {
      const int i = inner[at(q)];
      if (i >= j) continue;
      iw_[at(w_[at(j)]++)] = i;
      iw_[at(w_[at(i)]++)] = j;
    }
  amd_2(n, pe_.data(), iw_.data(), len_.data(), static_cast<int>(iw_.size()), entries, nv_.data(), next_.data(),
        last_.data(), head_.data(), elen_.data(), degree_.data(), w_.data(), control_.data(), nullptr);
}

}  // namespace oba::qp
