// A warmed-up frame of a crowded scene (the paper's Cubejam) allocates
// nothing (issue #17; 3,761 allocations in the 3 frames measured here
// before the changes that made it so): the collision layer (the islands'
// detectors and the island links'), the islands' lists, the position
// update's close pairs, critical vertices, iterates and contacts, the
// stages' bookkeeping, the frame loop's own arrays, the QP layer's
// problems, results and matrices and its work vectors (Eigen views onto
// storage that only grows, qp/storage.h), its fill-reducing order
// (qp/amd_ordering.h) and its simplicial LDLᵀ of K and of the normal
// equations (qp/simplicial_ldlt.h), a new sparsity pattern's analysis
// included, all reuse storage from frame to frame.
//
// The frames run on one thread (see the test). The frame measured is a repeated one: after warm-up frames the state is
// saved, a few frames run, the state is restored and the same frames run
// again with every allocation recorded. They give the same state hashes, so
// every container meets the sizes it already had, and a growing container
// (a pair seen for the first time) cannot excuse an allocation. Each
// allocation (malloc and its kin, which operator new and Eigen call) is
// attributed to the innermost oba function on its call stack (backtrace, and
// the executable's own symbol table).
#include <cxxabi.h>
#include <dlfcn.h>
#include <elf.h>
#include <execinfo.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <string>
#include <vector>

#include "oba/scene/scene_loader.h"
#include "oba/sim/frame_loop.h"
#include "oba/world/state_hash.h"

namespace {

constexpr int kMaxDepth = 64;
constexpr long kMaxRecorded = 1 << 16;

struct Recorded {
  std::array<void*, kMaxDepth> frames;
  int depth;
};

std::atomic<bool> g_recording{false};
std::atomic<long> g_count{0};
thread_local bool t_in_hook = false;
Recorded* g_recorded = nullptr;  // kMaxRecorded stacks, allocated before recording

void record_allocation() {
  if (!g_recording.load(std::memory_order_relaxed) || t_in_hook) return;
  t_in_hook = true;
  const long k = g_count.fetch_add(1, std::memory_order_relaxed);
  if (k < kMaxRecorded) g_recorded[k].depth = backtrace(g_recorded[k].frames.data(), kMaxDepth);
  t_in_hook = false;
}

}  // namespace

// The C allocation functions, interposed for this binary: operator new and
// Eigen's aligned_malloc both come here. Not in the sanitizers' builds,
// whose allocator replaces them too.
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
void* __libc_memalign(std::size_t align, std::size_t size);
void __libc_free(void* p);

void* malloc(std::size_t size) {
  record_allocation();
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) {
  record_allocation();
  return __libc_calloc(count, size);
}
void* realloc(void* p, std::size_t size) {
  record_allocation();
  return __libc_realloc(p, size);
}
void* aligned_alloc(std::size_t align, std::size_t size) {
  record_allocation();
  return __libc_memalign(align, size);
}
void* memalign(std::size_t align, std::size_t size) {
  record_allocation();
  return __libc_memalign(align, size);
}
int posix_memalign(void** out, std::size_t align, std::size_t size) {
  record_allocation();
  void* p = __libc_memalign(align, size);
  if (p == nullptr) return ENOMEM;
  *out = p;
  return 0;
}
void free(void* p) { __libc_free(p); }
}

namespace oba {
namespace {

// The functions of this executable from its ELF symbol table (local ones
// too, which dladdr cannot name: the anonymous-namespace helpers, and the
// targets of tail calls whose callers leave no frame).
class FunctionTable {
 public:
  FunctionTable() {
    Dl_info self;
    if (dladdr(reinterpret_cast<void*>(&dummy), &self) == 0) return;
    base_ = reinterpret_cast<std::uintptr_t>(self.dli_fbase);
    std::ifstream file("/proc/self/exe", std::ios::binary);
    const std::string elf((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
    if (elf.size() < sizeof(Elf64_Ehdr)) return;
    Elf64_Ehdr header;
    std::memcpy(&header, elf.data(), sizeof header);
    std::vector<Elf64_Shdr> sections(header.e_shnum);
    std::memcpy(sections.data(), elf.data() + header.e_shoff, sections.size() * sizeof(Elf64_Shdr));
    for (const Elf64_Shdr& sh : sections) {
      if (sh.sh_type != SHT_SYMTAB) continue;
      const char* names = elf.data() + sections[sh.sh_link].sh_offset;
      for (size_t k = 0; k < sh.sh_size / sizeof(Elf64_Sym); ++k) {
        Elf64_Sym sym;
        std::memcpy(&sym, elf.data() + sh.sh_offset + k * sizeof(Elf64_Sym), sizeof sym);
        if (ELF64_ST_TYPE(sym.st_info) == STT_FUNC && sym.st_size > 0)
          functions_.push_back({sym.st_value, sym.st_size, names + sym.st_name});
      }
    }
    std::sort(functions_.begin(), functions_.end(), [](const auto& a, const auto& b) { return a.start < b.start; });
  }

  bool loaded() const { return !functions_.empty(); }

  // The mangled name of the function holding code address `pc` ("" if none).
  std::string name_at(const void* pc) const {
    const std::uintptr_t a = reinterpret_cast<std::uintptr_t>(pc) - base_;
    auto it = std::upper_bound(functions_.begin(), functions_.end(), a,
                               [](std::uintptr_t v, const Function& f) { return v < f.start; });
    if (it == functions_.begin()) return "";
    --it;
    return a < it->start + it->size ? it->name : "";
  }

 private:
  struct Function {
    std::uintptr_t start, size;
    std::string name;
  };
  static void dummy() {}
  std::uintptr_t base_ = 0;
  std::vector<Function> functions_;
};

// The innermost oba function of a recorded stack, mangled ("" if none).
// Return addresses point just past their call, hence the - 1.
std::string innermost_oba_function(const FunctionTable& table, const Recorded& r) {
  for (int i = 1; i < r.depth; ++i) {  // frame 0 is record_allocation's caller
    const std::string s = table.name_at(static_cast<const char*>(r.frames[static_cast<size_t>(i)]) - 1);
    // qp::grown_head only grows the buffer its caller asks for: the
    // allocation is the caller's.
    if (s.find("grown_head") != std::string::npos) continue;
    if (s.starts_with("_ZN3oba") || s.starts_with("_ZNK3oba")) return s;
  }
  return "";
}

std::string demangled(const std::string& mangled) {
  int status = 0;
  char* d = abi::__cxa_demangle(mangled.c_str(), nullptr, nullptr, &status);
  std::string out = status == 0 && d != nullptr ? d : mangled;
  std::free(d);
  return out;
}

struct BodyState {
  Vec3 x, p, l, a, alpha;
  Quat q;
};

TEST(FrameAllocation, WarmCubejamFrameAllocatesNothing) {
  Result<World> loaded = load_scene_file(std::string(OBA_SOURCE_DIR) + "/scenes/cubejam.json");
  ASSERT_TRUE(loaded.ok()) << loaded.error();
  World world = std::move(loaded).value();
  // On one thread: the polish keeps its storage per thread (qp/polish.cpp),
  // grown to the largest QP that thread has met, and which thread meets
  // which island changes from run to run with several.
  world.settings.solver.threads = 1;
  FrameLoop sim(world);
  constexpr int kWarmUp = 20, kMeasured = 3;
  for (int f = 0; f < kWarmUp; ++f) sim.step();

  // Save, run kMeasured frames, restore: the caches are dropped at both
  // starts so that the two runs are the same frames bit for bit.
  std::vector<BodyState> saved;
  for (const Body& b : world.bodies) saved.push_back({b.x, b.p, b.l, b.a, b.alpha, b.q});
  const int frame = world.frame;
  const double time = world.time;
  auto restore = [&] {
    for (size_t i = 0; i < saved.size(); ++i) {
      Body& b = world.bodies[i];
      b.x = saved[i].x, b.p = saved[i].p, b.l = saved[i].l, b.a = saved[i].a, b.alpha = saved[i].alpha;
      b.q = saved[i].q;
    }
    world.frame = frame;
    world.time = time;
    sim.reset_caches();
  };
  std::vector<std::uint64_t> first, second;
  first.reserve(kMeasured);
  second.reserve(kMeasured);
  // Twice, so that every island's worker has met its island's sizes once
  // in the very assignment of workers that the measured pass repeats.
  int pairs = 0;
  for (int pass = 0; pass < 2; ++pass) {
    restore();
    first.clear();
    for (int f = 0; f < kMeasured; ++f) {
      const FrameStats s = sim.step();
      first.push_back(s.state_hash);
      pairs = std::max(pairs, s.close_pairs);
    }
  }
  restore();

  std::vector<Recorded> recorded(static_cast<size_t>(kMaxRecorded));
  g_recorded = recorded.data();
  void* warm[4];
  backtrace(warm, 4);  // backtrace loads its unwinder on first use
  g_count = 0;
  g_recording = true;
  for (int f = 0; f < kMeasured; ++f) second.push_back(sim.step().state_hash);
  g_recording = false;
  ASSERT_EQ(first, second) << "the repeated frames differ: the measurement would not be of the same sizes";
  EXPECT_GT(pairs, 100);  // crowded: the cubes are sliding down the channel together

  // Attribute each allocation (the first kMaxRecorded of them), for the
  // report of a failure.
  const FunctionTable table;
  ASSERT_TRUE(table.loaded()) << "no symbol table in /proc/self/exe";
  const long total = g_count.load();
  std::map<std::string, long> by_function;
  for (long k = 0; k < std::min(total, kMaxRecorded); ++k) {
    const std::string f = innermost_oba_function(table, recorded[static_cast<size_t>(k)]);
    by_function[f.empty() ? "(no oba function)" : demangled(f)] += 1;
  }
  std::printf("%d frames of Cubejam after frame %d: %ld allocations\n", kMeasured, kWarmUp, total);
  std::string report;
  for (const auto& [f, n] : by_function) report += "  " + std::to_string(n) + "  " + f + "\n";
  EXPECT_EQ(total, 0) << "allocations in a warmed-up frame, by innermost oba function:\n" << report;
}

}  // namespace
}  // namespace oba
