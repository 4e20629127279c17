# Firmware tests: the core cases under GoogleTest on the host, plus the cross images and QEMU checks.
add_library(wmaze_firmware_cases STATIC cases/arcos_cases.cpp cases/ir_cases.cpp)
target_link_libraries(wmaze_firmware_cases PUBLIC wmaze::firmware_host)
wmaze_warnings(wmaze_firmware_cases)

add_executable(wmaze_firmware_tests core_cases_test.cpp injection_link_test.cpp host_port_test.cpp hw_conversions_test.cpp)
target_link_libraries(wmaze_firmware_tests PRIVATE wmaze_firmware_cases GTest::gtest_main)
wmaze_warnings(wmaze_firmware_tests)
include(GoogleTest)
gtest_discover_tests(wmaze_firmware_tests TEST_PREFIX "firmware." DISCOVERY_TIMEOUT 30 PROPERTIES LABELS input)
wmaze_input_test(wmaze_firmware_tests)

# Boots a cross image in QEMU on ptys it owns and checks the protocol over the serial line.
add_executable(wmaze_qemu_conformance qemu_conformance.cpp)
target_link_libraries(wmaze_qemu_conformance PRIVATE wmaze::firmware_core)
wmaze_warnings(wmaze_qemu_conformance)

# Cross images (built by firmware/images/cross_builds.cmake): budgets, symbols, semihosted core tests, QEMU
# conformance, flash dry runs. A missing cross compiler or QEMU makes these fail with the reason; nothing skips.
find_program(WMAZE_QEMU_ARM qemu-system-arm)
set(fail_script ${CMAKE_CURRENT_SOURCE_DIR}/fail.cmake)
set(check_script ${PROJECT_SOURCE_DIR}/firmware/images/check_image.cmake)
set(machine_lm3s6965 lm3s6965evb)
set(machine_stm32f1 stm32vldiscovery)
set(budget_arcos 32768 8192)
set(budget_ir 8192 2048)
set(budget_arcos-hw ${budget_arcos})
set(budget_ir-hw ${budget_ir})

function(wmaze_failing_test name why)
  add_test(NAME ${name} COMMAND ${CMAKE_COMMAND} "-DWHY=${why}" -P ${fail_script})
endfunction()

foreach(board IN LISTS WMAZE_CROSS_BOARDS)
  set(images ${WMAZE_CROSS_DIR_${board}}/images)
  foreach(image arcos ir arcos-hw ir-hw)
    set(elf ${images}/${image}-${board}.elf)
    list(GET budget_${image} 0 flash)
    list(GET budget_${image} 1 ram)
    set(prefix firmware.cross.${image}-${board})
    if(WMAZE_CROSS_MISSING)
      wmaze_failing_test(${prefix}.within_budget "${WMAZE_CROSS_MISSING}")
      wmaze_failing_test(${prefix}.no_heap_exceptions_rtti "${WMAZE_CROSS_MISSING}")
      if(NOT image MATCHES "-hw$")
        wmaze_failing_test(firmware.qemu.${image}-${board}.conformance "${WMAZE_CROSS_MISSING}")
      endif()
      continue()
    endif()
    add_test(NAME ${prefix}.within_budget
             COMMAND ${CMAKE_COMMAND} -DELF=${elf} -DSIZE=${WMAZE_ARM_SIZE} -DNM=${WMAZE_ARM_NM}
                     -DFLASH_BUDGET=${flash} -DRAM_BUDGET=${ram} -DCHECK=size -P ${check_script})
    add_test(NAME ${prefix}.no_heap_exceptions_rtti
             COMMAND ${CMAKE_COMMAND} -DELF=${elf} -DSIZE=${WMAZE_ARM_SIZE} -DNM=${WMAZE_ARM_NM} -DCHECK=symbols
                     -P ${check_script})
    if(image MATCHES "-hw$")
      # The -hw images talk to real peripherals, not to the injection link: no conformance run (see hw-tests).
    elseif(NOT WMAZE_QEMU_ARM)
      wmaze_failing_test(firmware.qemu.${image}-${board}.conformance "qemu-system-arm is not installed: install qemu-system-arm")
    else()
      add_test(NAME firmware.qemu.${image}-${board}.conformance
               COMMAND wmaze_qemu_conformance --qemu ${WMAZE_QEMU_ARM} --machine ${machine_${board}} --image ${elf}
                       --device ${image} --nm ${WMAZE_ARM_NM})
      set_tests_properties(firmware.qemu.${image}-${board}.conformance PROPERTIES TIMEOUT 60 RUN_SERIAL ON)  # timing is judged on the host clock
    endif()
    # The flash targets' commands, checked without a probe.
    set(flash_dir ${WMAZE_CROSS_DIR_${board}})
    if(board STREQUAL "lm3s6965")
      set(cfg board/ek-lm3s6965.cfg)
    else()
      set(cfg board/stm32vldiscovery.cfg)
    endif()
    if(NOT WMAZE_CROSS_MISSING)
      add_test(NAME firmware.flash.${image}-${board}.openocd_dry_run
               COMMAND ${CMAKE_COMMAND} -DWMAZE_FLASH_DRY_RUN=ON -P ${flash_dir}/flash-${image}-${board}-openocd.cmake)
      set_tests_properties(firmware.flash.${image}-${board}.openocd_dry_run PROPERTIES
        PASS_REGULAR_EXPRESSION "flash \\(dry run\\): [^ ]*openocd -f ${cfg} -c program [^ ]*/images/${image}-${board}\\.elf verify reset exit")
      if(board STREQUAL "stm32f1")
        add_test(NAME firmware.flash.${image}-${board}.stm32flash_dry_run
                 COMMAND ${CMAKE_COMMAND} -DWMAZE_FLASH_DRY_RUN=ON -P ${flash_dir}/flash-${image}-${board}-stm32flash.cmake)
        set_tests_properties(firmware.flash.${image}-${board}.stm32flash_dry_run PROPERTIES
          PASS_REGULAR_EXPRESSION "flash \\(dry run\\): [^ ]*stm32flash -w [^ ]*/images/${image}-${board}\\.bin -v -g 0x08000000 /dev/ttyUSB0")
      endif()
    endif()
  endforeach()
endforeach()

# The shared core test cases, cross-compiled and run on both boards under QEMU semihosting.
foreach(board IN LISTS WMAZE_CROSS_BOARDS)
  set(name firmware.qemu.core-tests-${board})
  if(WMAZE_CROSS_MISSING)
    wmaze_failing_test(${name} "${WMAZE_CROSS_MISSING}")
  elseif(NOT WMAZE_QEMU_ARM)
    wmaze_failing_test(${name} "qemu-system-arm is not installed: install qemu-system-arm")
  else()
    add_test(NAME ${name}
             COMMAND ${WMAZE_QEMU_ARM} -M ${machine_${board}} -nographic -monitor none -serial none
                     -semihosting-config enable=on,target=native
                     -kernel ${WMAZE_CROSS_DIR_${board}}/images/core-tests-${board}.elf)
    set_tests_properties(${name} PROPERTIES TIMEOUT 60
      PASS_REGULAR_EXPRESSION "[1-9][0-9]* passed, 0 failed" FAIL_REGULAR_EXPRESSION "\\[FAIL\\]")
  endif()
endforeach()

# The board drivers (firmware/ports/<board>/devices.cpp) on QEMU: the semihosted cases, and the register writes
# to the peripherals QEMU does not model, read from its unimplemented-device log.
foreach(board IN LISTS WMAZE_CROSS_BOARDS)
  set(name firmware.qemu.hw-tests-${board})
  if(WMAZE_CROSS_MISSING)
    wmaze_failing_test(${name} "${WMAZE_CROSS_MISSING}")
  elseif(NOT WMAZE_QEMU_ARM)
    wmaze_failing_test(${name} "qemu-system-arm is not installed: install qemu-system-arm")
  else()
    add_test(NAME ${name}
             COMMAND ${CMAKE_COMMAND} -DQEMU=${WMAZE_QEMU_ARM} -DMACHINE=${machine_${board}}
                     -DIMAGE=${WMAZE_CROSS_DIR_${board}}/images/hw-tests-${board}.elf
                     -DEXPECTED=${CMAKE_CURRENT_SOURCE_DIR}/hw/${board}_expected_writes.txt
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/hw/run_hw_tests.cmake)
    set_tests_properties(${name} PROPERTIES TIMEOUT 150)
  endif()
endforeach()
