"""The person at the monitor's page (``hrc run TREE --participant web``) in a real browser:
Playwright driving Debian's chromium (tests/browser.py). The run starts once the page has
connected and waits for each answer; nothing here waits on the wall clock but Playwright's
wait-for-a-condition.
"""

from __future__ import annotations

import json
from pathlib import Path

from browser import WAIT_MS, running, url_of, watch_errors

#: A gamepad the page finds through the Gamepad API; the test moves its axis 0 (window.__pad).
FAKE_GAMEPAD = """
window.__pad = {id: "test pad", index: 0, connected: true, mapping: "standard", timestamp: 0,
                axes: [0, 0], buttons: []};
Object.defineProperty(navigator, "getGamepads", {value: () => [window.__pad], configurable: true});
"""

STICK_TREE = """\
version: 1
name: stick
blackboard: {parts: [go, stay], step: 2, gaze: ball_red}
root:
  sequence:
    - person_begins: {head_start: head}
    - joystick:
        sees: {step: "{step}", gaze: "{gaze}"}
        samples: feedback
        child:
          sequence:
            - request_part: {parts: "{parts}", part: first, name: first}
            - wait: {seconds: 0.1}
            - request_part: {parts: "{parts}", part: second, name: second}
            - wait: {seconds: 0.1}
    - joystick_reward: {samples: "{feedback}", reward: r}
"""


def finish(proc) -> tuple[int, str]:
    """Its exit code and stderr, once the run has ended (``running`` kills one that does not)."""
    code = proc.wait(timeout=WAIT_MS / 1000)
    _, err = proc.communicate()
    return code, err


def test_the_person_picks_a_card_and_likes_it_at_the_page(browser, tmp_path: Path):
    report = tmp_path / "report.json"
    with running(
        "run",
        "box_assembly",
        "--participant",
        "web",
        "--physics",
        "kinematic",
        "--set",
        "deviation_plan={heater: slip}",
        "--monitor-speed",
        "50",
        "--report",
        str(report),
        "--quiet",
    ) as proc:
        page = browser.new_page()
        errors = watch_errors(page)
        page.goto(url_of(proc))
        page.wait_for_selector("#person:not([hidden])", timeout=WAIT_MS)  # the panel, before any question
        card = '#person[data-open="yes"] .person-option[data-value="pick_place tray"]'
        page.wait_for_selector(card, timeout=WAIT_MS)
        assert page.locator("#person-question").text_content() == "What should the robot do? Pick a card:"
        assert (
            page.locator("#person .person-title").text_content() == "Deviation at step 'heater': grasp_missed"
        )
        cards = page.locator("#person .person-option")
        assert cards.evaluate_all("bs => bs.map(b => b.dataset.value)") == [
            "retry",
            "pick_place tray",
            "pick_place ring",
            "giveup",
        ]
        assert "[ pick_place tray ]" in (page.locator(card).text_content() or "")
        assert "Execute" in (page.locator(card).text_content() or "")
        page.click(card)
        # like or dislike, by the keyboard: its number, then Enter
        page.wait_for_selector('#person[data-open="yes"] .person-option[data-value="like"]', timeout=WAIT_MS)
        assert "by: pick_place tray" in (page.locator("#person-question").text_content() or "")
        page.keyboard.press("1")
        page.wait_for_selector('.person-option.picked[data-value="like"]', timeout=WAIT_MS)
        page.keyboard.press("Enter")
        page.wait_for_selector('#person[data-open="no"]', timeout=WAIT_MS)
        code, err = finish(proc)
        assert code == 0, err
        (entry,) = json.loads(report.read_text())["episodes"][0]["deviations"]
        assert entry["action"] == "pick_place tray" and entry["asked"] == 1 and entry["liked"] is True
        assert not errors, errors
        page.close()


def test_the_person_types_letters_and_moves_the_stick_by_pointer_and_gamepad(browser, tmp_path: Path):
    tree = tmp_path / "stick.yaml"
    tree.write_text(STICK_TREE)
    report, log = tmp_path / "report.json", tmp_path / "events.jsonl"
    with running(
        "run", str(tree), "--participant", "web", "--report", str(report), "--log", str(log), "--quiet"
    ) as proc:
        page = browser.new_page()
        errors = watch_errors(page)
        page.add_init_script(FAKE_GAMEPAD)
        page.goto(url_of(proc))
        # letters: a wrong answer is refused with the reason, then a right one is taken
        page.wait_for_selector("#person-text", timeout=WAIT_MS)
        assert "type the letters you put down yourself first" in (
            page.locator("#person-question").text_content() or ""
        )
        page.fill("#person-text", "r2")
        page.keyboard.press("Enter")
        page.wait_for_selector("#person-error:not([hidden])", timeout=WAIT_MS)
        assert page.locator("#person-error").text_content() == "type the letters A to Z only, e.g. ROBOT"
        page.fill("#person-text", "ro")
        page.click("#person-send")
        # the first question inside the joystick's action: the stick shows, and is held to the right
        page.wait_for_selector('.person-option[data-value="go"]', timeout=WAIT_MS)
        page.wait_for_selector("#person-stick", state="visible", timeout=WAIT_MS)
        box = page.locator("#person-stick").bounding_box()
        assert box is not None
        middle, y = box["x"] + box["width"] / 2, box["y"] + box["height"] / 2
        page.mouse.move(middle, y)
        page.mouse.down()
        page.mouse.move(middle + 0.35 * box["width"], y, steps=5)  # 70 % of the way to the right
        page.wait_for_function(
            "Number(document.querySelector('#person-stick').dataset.value) > 50", timeout=WAIT_MS
        )
        pushed = int(page.locator("#person-stick").get_attribute("data-value") or "0")
        page.keyboard.press("1")  # the first option, go, while the stick is held
        page.keyboard.press("Enter")
        # the second question: let go of the stick (it springs back), then the gamepad pulls it left
        page.wait_for_selector('#person[data-open="yes"] #person-question', timeout=WAIT_MS)
        page.wait_for_function(
            "document.querySelector('#person-question')?.textContent === 'Which part do you want next?' "
            "&& !document.querySelector('.person-option').disabled",
            timeout=WAIT_MS,
        )
        # what the robot showed when the stick was read: the step and the ball looked at
        assert page.locator(".person-stick-step").text_content() == "Step 2 · the robot shows gaze: ball_red"
        page.mouse.up()
        page.wait_for_selector('#person-stick[data-value="0"]', timeout=WAIT_MS)
        page.evaluate("window.__pad.axes[0] = -0.5")
        page.wait_for_selector('#person-stick[data-value="-50"]', timeout=WAIT_MS)
        page.click('.person-option[data-value="stay"]')
        code, err = finish(proc)
        assert code == 0, err
        episode = json.loads(report.read_text())["episodes"][0]
        readings = episode["joystick_rewards"][0]["readings"]
        assert set(readings) == {float(pushed), -50.0}  # held while the first was answered; then the pad
        assert readings[0] == pushed and readings[-1] == -50.0
        events = [json.loads(line) for line in log.read_text().splitlines()]
        said = [
            (e["action"], e.get("head_start", e.get("part")))
            for e in events
            if e.get("event") == "participant"
        ]
        assert said == [("begin", "RO"), ("request", "go"), ("request", "stay")]
        assert not errors, errors
        page.close()
