#pragma once
// The fixture of the learned store's contract (test_store_contract.cpp, which instantiates it
// over every registered backend, and test_store_import.cpp): each test gets a fresh scratch
// location and is skipped, with the reason, on a backend that has none here.

#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "sbcorla/chunks/store_factory.hpp"
#include "support/store_locations.hpp"

namespace sbcorla {

class StoreContract : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    scratch_ = std::make_unique<test::ScratchStore>(GetParam());
    if (!scratch_->available()) GTEST_SKIP() << scratch_->why();
  }
  [[nodiscard]] const std::string& location() const { return scratch_->location(); }
  [[nodiscard]] std::shared_ptr<LearnedStore> open(StoreAccess access = StoreAccess::ReadWrite) const {
    return openStore(location(), access);
  }

 private:
  std::unique_ptr<test::ScratchStore> scratch_;
};

}  // namespace sbcorla
