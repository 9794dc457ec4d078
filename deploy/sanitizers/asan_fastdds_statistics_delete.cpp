// The one ASan suppression of the ASan+UBSan build (debug-asan preset): one delete of Fast DDS.
//
// Fast DDS 2.9.1 as Debian builds it (libfastrtps2.9 2.9.1+ds-1+deb12u2, FASTDDS_STATISTICS on)
// keeps a std::unique_ptr<StatisticsAncillary> in every RTPS reader and writer
// (fastdds/statistics/rtps/StatisticsCommon.hpp, StatisticsListenersImpl::members_) holding a
// StatisticsReaderAncillary (64 bytes) or StatisticsWriterAncillary (88 bytes), and
// StatisticsAncillary (56 bytes) has no virtual destructor. So the reader's and the writer's
// destructor free it with the sized operator delete of the base: UB in Fast DDS, fixed upstream
// by eProsima/Fast-DDS#4448 (backports #4459, #4460: "Add missing virtual destructor for
// StatisticsAncillary"), not in Debian 12. ASan reports it and aborts on the first reader deleted
// (every Reader<> of adcs_dds, so every rig process and test that stops), then on each writer:
//
//   ERROR: AddressSanitizer: new-delete-type-mismatch on 0x606000004e80 in thread T0:
//     object passed to delete has wrong type:
//     size of the allocated type:   64 bytes;
//     size of the deallocated type: 56 bytes.
//     #0 operator delete(void*, unsigned long) ../../../../src/libsanitizer/asan/asan_new_delete.cpp:164
//     #1 eprosima::fastrtps::rtps::RTPSReader::~RTPSReader() (libfastrtps.so.2.9+0x2f13b5)
//     #2 eprosima::fastrtps::rtps::StatelessReader::~StatelessReader() (libfastrtps.so.2.9+0x2ea9d8)
//     #3 eprosima::fastrtps::rtps::RTPSParticipantImpl::deleteUserEndpoint(GUID_t const&)
//     #4 eprosima::fastrtps::rtps::RTPSDomainImpl::removeRTPSWriter(RTPSWriter*)
//     #5 eprosima::fastdds::dds::DataReaderImpl::stop()
//     #6 eprosima::fastdds::dds::DataReaderImpl::~DataReaderImpl()
//     #8 eprosima::fastdds::dds::SubscriberImpl::delete_datareader(DataReader const*)
//     #9 adcs::dds::Participant::DeleteReader(DataReader*) common/dds/src/participant.cpp:114
//     #10 adcs::dds::Reader<adcs::msg::LoopTimingPubSubType>::~Reader() common/dds/include/adcs/dds/endpoints.h:97
//   allocated by thread T0 here:
//     #0 operator new(unsigned long) ../../../../src/libsanitizer/asan/asan_new_delete.cpp:95
//     #1 eprosima::fastdds::statistics::StatisticsReaderImpl::StatisticsReaderImpl() (libfastrtps.so.2.9+0x60b536)
//
// and the same for writers (88 bytes allocated, 56 deallocated):
//     #1 eprosima::fastrtps::rtps::RTPSWriter::~RTPSWriter() (libfastrtps.so.2.9+0x28c43b)
//     #2 eprosima::fastrtps::rtps::StatefulWriter::~StatefulWriter() (libfastrtps.so.2.9+0x2adfe8)
//     #3 eprosima::fastrtps::rtps::RTPSParticipantImpl::deleteUserEndpoint(GUID_t const&)
//     #5 eprosima::fastrtps::rtps::WLP::~WLP()   (or DataWriterImpl::~DataWriterImpl() ...)
//   allocated by: eprosima::fastdds::statistics::StatisticsWriterImpl::StatisticsWriterImpl()
//
// Why not a suppressions file: ASan's (GCC 12's libasan) knows only interceptor_name,
// interceptor_via_fun, interceptor_via_lib and odr_violation (LLVM 17 adds
// alloc_dealloc_mismatch, a different check); none of them applies to new-delete-type-mismatch,
// whose only switch is the process-wide ASAN_OPTIONS=new_delete_type_mismatch=0, which would
// drop the check for all of this project's code too. Instead this file replaces the sized
// operator delete of each executable of the ASan build (an executable's definition comes
// before libasan's, for the libraries too). A call is let through unsized (still checked for
// double free and alloc/dealloc mismatch, only not for its size) when both hold:
//   - its return address lies inside RTPSReader::~RTPSReader() or RTPSWriter::~RTPSWriter()
//     (the base-object destructors, resolved in the loaded libfastrtps at the first call), and
//   - its size is 56, sizeof(StatisticsAncillary) in that library; the other deletes of the
//     two destructors (of other sizes) stay checked.
// Every other call goes on to libasan's sized delete unchanged. If Debian's Fast DDS changes
// (a fixed one deletes through a virtual destructor, with the right size), nothing matches
// any more and nothing is hidden. The definition is weak: a test binary that replaces operator
// delete itself (tests/support/allocation_counter.cpp, tests/rig/thread_allocation_counter.cpp)
// keeps its own, and there ASan checks no sizes at all.
//
// asan_suppression_test.cpp checks both halves: a reader and a writer are deleted without a
// report, and a mismatch in this project's code is still reported. Linked by CMakeLists.txt here.
#include <dlfcn.h>
#include <link.h>

#include <cstddef>
#include <cstdint>
#include <new>

namespace {

// sizeof(eprosima::fastdds::statistics::StatisticsAncillary) in libfastrtps2.9 2.9.1+ds-1+deb12u2.
constexpr std::size_t kStatisticsAncillarySize = 56;

using SizedDelete = void (*)(void*, std::size_t) noexcept;

struct Frame {
  std::uintptr_t begin{0};
  std::uintptr_t end{0};
};

struct Resolved {
  SizedDelete next{nullptr};  // libasan's operator delete(void*, std::size_t)
  Frame frames[2];            // RTPSReader::~RTPSReader(), RTPSWriter::~RTPSWriter() (D2 = D1)
};

Frame FrameOf(const char* mangled) {
  void* const address = dlsym(RTLD_DEFAULT, mangled);
  if (address == nullptr) return {};  // an executable without Fast DDS
  Dl_info info{};
  void* entry = nullptr;  // the symbol's ElfW(Sym), for its size
  if (dladdr1(address, &info, &entry, RTLD_DL_SYMENT) == 0 || entry == nullptr) return {};
  const auto begin = reinterpret_cast<std::uintptr_t>(address);
  return {begin, begin + static_cast<const ElfW(Sym)*>(entry)->st_size};
}

const Resolved& Resolve() {
  static const Resolved resolved = [] {
    Resolved r;
    r.next = reinterpret_cast<SizedDelete>(dlsym(RTLD_NEXT, "_ZdlPvm"));
    r.frames[0] = FrameOf("_ZN8eprosima8fastrtps4rtps10RTPSReaderD2Ev");
    r.frames[1] = FrameOf("_ZN8eprosima8fastrtps4rtps10RTPSWriterD2Ev");
    return r;
  }();
  return resolved;
}

bool Suppressed(const Resolved& r, const void* return_address, std::size_t size) {
  if (size != kStatisticsAncillarySize) return false;
  const auto pc = reinterpret_cast<std::uintptr_t>(return_address);
  for (const Frame& f : r.frames) {
    if (pc > f.begin && pc <= f.end) return true;  // a return address follows its call
  }
  return false;
}

}  // namespace

__attribute__((weak, noinline)) void operator delete(void* p, std::size_t size) noexcept {
  const Resolved& r = Resolve();
  if (r.next == nullptr || Suppressed(r, __builtin_return_address(0), size)) {
    ::operator delete(p);
    return;
  }
  r.next(p, size);
}
