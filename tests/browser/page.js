// page.js - what the browser tests share: opening a page from a file:// URL
// with every other request refused and counted, console errors and page
// exceptions collected, until the page says it is `ready` (a data attribute
// on <body>) or failed (data-error).
'use strict';
const path = require('path');

// Returns {page, problems, requests}.
async function openPage(browser, html, { viewport, ready, timeout }) {
  const page = await browser.newPage({ viewport, deviceScaleFactor: 1 });
  const problems = [], requests = [];
  const url = 'file://' + path.resolve(html);
  page.on('console', m => { if (m.type() === 'error') problems.push('console: ' + m.text()); });
  page.on('pageerror', e => problems.push('exception: ' + e.message));
  await page.route('**/*', route => {
    if (route.request().url() === url) return route.continue();
    requests.push(route.request().url());
    return route.abort();
  });
  await page.goto(url);
  await page.waitForFunction(name => document.body.dataset[name] || document.body.dataset.error,
                             ready, { timeout });
  const error = await page.evaluate(() => document.body.dataset.error);
  if (error) problems.push('data-error: ' + error);
  return { page, problems, requests };
}

module.exports = { openPage };
