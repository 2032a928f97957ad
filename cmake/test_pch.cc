// SPDX-License-Identifier: GPL-3.0-or-later
// The source of hevctl_test_pch (CMakeLists.txt), the target that builds the precompiled
// header every test executable reuses. It has no code of its own.
